# pd gains tuned by the robust protocol (GA, fitness eq. 35 over basic, uncertainty, payload, noise, wind; noise seeds 1-3; vehicle ardrone, trajectory square)
# command: rmfc tune --controller pd --workers 2 --scenarios basic uncertainty payload noise wind --seeds 3 --out config/gains/pd.yaml
# seed 1, 12 generations x 24, the trajectory's horizon, 88 s wall on 2 workers
# best fitness per generation: 0.035459, 0.033236, 0.028724, 0.027421, 0.027226, 0.027198, 0.027194, 0.027137, 0.026928, 0.026848, 0.026689, 0.026531
pd:
  kp: [5.705344003, 6.947522979, 12.0, 161.406331554, 113.96921197, 24.636210005]
  kd: [4.206205271, 4.5083136, 5.420590349, 23.854028953, 25.259445092, 8.277416895]
tuned: {plant: paper, vehicle: ardrone, trajectory: square, duration: 0.0, scenarios: [basic, uncertainty, payload, noise, wind], seeds: 3}
options: {command_filter_wn: 60.0}
