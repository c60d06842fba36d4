# se3 gains tuned by the robust protocol (GA, fitness eq. 35 over basic, uncertainty, payload, noise, wind; noise seeds 1-3; vehicle crazyflie, trajectory square)
# command: rmfc tune --controller se3 --vehicle crazyflie --gains config/gains/robust-rotorpy-crazyflie/se3.yaml --workers 2 --scenarios basic uncertainty payload noise wind --seeds 3 --out config/gains/robust-crazyflie/se3.yaml --overwrite
# seed 1, 12 generations x 24, the trajectory's horizon, 107 s wall on 2 workers
# best fitness per generation: 0.004275, 0.004275, 0.004275, 0.004268, 0.004267, 0.004266, 0.004264, 0.004264, 0.004261, 0.004260, 0.004259, 0.004259
# published gains (RotorPy 3.0.0 SE3Control with crazyflie_params) in the first population: fitness 0.018223
se3:
  k_x: [21.147652637, 19.750719299, 32.655]
  k_v: [3.43000124, 4.092463292, 11.097836486]
  k_R: [137.238992953, 140.190156694, 10.364079654]
  k_W: [51.513985373, 54.666562872, 75.353058121]
tuned:
  plant: paper
  vehicle: crazyflie
  trajectory: square
  duration: 0.0
  scenarios: [basic, uncertainty, payload, noise, wind]
  seeds: 3
options: {command_filter_wn: 60.0}
