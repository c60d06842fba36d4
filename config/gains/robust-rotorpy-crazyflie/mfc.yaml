# mfc gains tuned by the robust protocol (GA, fitness eq. 35 over basic, uncertainty, payload, noise, wind; noise seeds 1-3; vehicle rotorpy:crazyflie, trajectory square)
# command: rmfc tune --controller mfc --vehicle rotorpy:crazyflie --workers 2 --scenarios basic uncertainty payload noise wind --seeds 3 --out config/gains/robust-rotorpy-crazyflie/mfc.yaml --overwrite
# seed 1, 12 generations x 24, the trajectory's horizon, 175 s wall on 2 workers
# best fitness per generation: 857.370784, 857.370784, 857.370784, 857.234834, 857.144261, 857.143025, 857.142967, 857.142967, 857.142966, 857.142964, 857.142947, 857.142947
# the starting gains lost this vehicle: the first population also held them x (0.5, 0.625, 0.75, 0.875, 1.25, 1.5)
mfc:
  K_P: [19.775339798, 29.733823299, 25.13813342, 13.94951753, 23.210532969, 28.547059799]
  K_D: [4.958234038, 4.125908503, 5.627901913, 4.817846838, 4.582621056, 4.933855887]
  alpha_scale: [0.922439688, 0.849884766, 0.622477017, 1.22480629, 1.237767155, 0.799822432]
tuned:
  plant: paper
  vehicle: rotorpy:crazyflie
  trajectory: square
  duration: 0.0
  scenarios: [basic, uncertainty, payload, noise, wind]
  seeds: 3
options: {command_filter_wn: 60.0, window_position: 31, window_attitude: 11}
