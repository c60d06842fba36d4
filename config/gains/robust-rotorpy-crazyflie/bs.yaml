# bs gains tuned by the robust protocol (GA, fitness eq. 35 over basic, uncertainty, payload, noise, wind; noise seeds 1-3; vehicle rotorpy:crazyflie, trajectory square)
# command: rmfc tune --controller bs --vehicle rotorpy:crazyflie --workers 2 --scenarios basic uncertainty payload noise wind --seeds 3 --out config/gains/robust-rotorpy-crazyflie/bs.yaml --overwrite
# seed 1, 12 generations x 24, the trajectory's horizon, 176 s wall on 2 workers
# best fitness per generation: 0.013360, 0.013360, 0.013360, 0.011109, 0.011030, 0.010858, 0.010626, 0.010582, 0.010160, 0.009857, 0.009636, 0.009239
# the starting gains lost this vehicle: the first population also held them x (0.5, 0.625, 0.75, 0.875, 1.25, 1.5)
bs:
  a1: [4.950264888, 2.881793816, 6.635519084, 3.750690693, 2.22407694, 2.131105331]
  a2: [2.518918446, 2.596376853, 5.002160349, 3.319086008, 3.826089875, 2.166914931]
tuned:
  plant: paper
  vehicle: rotorpy:crazyflie
  trajectory: square
  duration: 0.0
  scenarios: [basic, uncertainty, payload, noise, wind]
  seeds: 3
options: {command_filter_wn: 60.0, window_position: 31, window_attitude: 11}
