# bs gains tuned by the robust protocol (GA, fitness eq. 35 over basic, uncertainty, payload, noise, wind; noise seeds 1-3; vehicle ardrone, trajectory square)
# command: rmfc tune --controller bs --workers 2 --scenarios basic uncertainty payload noise wind --seeds 3 --out config/gains/bs.yaml
# seed 1, 12 generations x 24, the trajectory's horizon, 90 s wall on 2 workers
# best fitness per generation: 0.002700, 0.002675, 0.002278, 0.002079, 0.002079, 0.002079, 0.002079, 0.002076, 0.002070, 0.002070, 0.002064, 0.002060
bs:
  a1: [4.53877057, 5.875100665, 6.836046927, 6.155211137, 4.862925496, 3.276489372]
  a2: [7.023802176, 6.399497219, 6.836117319, 6.034464938, 6.652969262, 3.205439969]
tuned: {plant: paper, vehicle: ardrone, trajectory: square, duration: 0.0, scenarios: [basic, uncertainty, payload, noise, wind], seeds: 3}
options: {command_filter_wn: 60.0, window_position: 31, window_attitude: 11}
