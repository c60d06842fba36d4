# se3 gains tuned by the robust protocol (GA, fitness eq. 35 over basic, uncertainty, payload, noise, wind; noise seeds 1-3; vehicle ardrone, trajectory square)
# command: rmfc tune --controller se3 --workers 2 --scenarios basic uncertainty payload noise wind --seeds 3 --out config/gains/se3.yaml
# seed 1, 12 generations x 24, the trajectory's horizon, 130 s wall on 2 workers
# best fitness per generation: 0.036568, 0.019177, 0.010233, 0.010233, 0.010233, 0.008803, 0.008721, 0.008621, 0.008116, 0.008116, 0.007782, 0.007264
se3:
  k_x: [16.852782908, 22.196180099, 27.853869568]
  k_v: [6.489025929, 6.65520336, 4.234591773]
  k_R: [15.233947296, 21.402729741, 21.138213514]
  k_W: [5.699495478, 5.703959322, 4.714436926]
tuned: {plant: paper, vehicle: ardrone, trajectory: square, duration: 0.0, scenarios: [basic, uncertainty, payload, noise, wind], seeds: 3}
options: {command_filter_wn: 60.0}
