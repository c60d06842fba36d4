# mfc gains tuned by the robust protocol (GA, fitness eq. 35 over basic, uncertainty, payload, noise, wind; noise seeds 1-3; vehicle crazyflie, trajectory square)
# command: rmfc tune --controller mfc --vehicle crazyflie --gains config/gains/robust-rotorpy-crazyflie/mfc.yaml --workers 2 --scenarios basic uncertainty payload noise wind --seeds 3 --out config/gains/robust-crazyflie/mfc.yaml --overwrite
# seed 1, 12 generations x 24, the trajectory's horizon, 95 s wall on 2 workers
# best fitness per generation: 857.142942, 857.142939, 857.142939, 857.142939, 857.142937, 857.142935, 857.142934, 857.142934, 857.142934, 857.142933, 857.142933, 857.142931
mfc:
  K_P: [18.374269739, 27.93380573, 20.706594017, 13.46934676, 23.191336901, 28.668167194]
  K_D: [4.911270267, 4.32036946, 5.414464063, 4.152198583, 4.613379195, 4.767897671]
  alpha_scale: [0.939595738, 0.796857555, 0.635899041, 1.156782205, 1.124037999, 0.804294965]
tuned:
  plant: paper
  vehicle: crazyflie
  trajectory: square
  duration: 0.0
  scenarios: [basic, uncertainty, payload, noise, wind]
  seeds: 3
options: {command_filter_wn: 60.0, window_position: 31, window_attitude: 11}
