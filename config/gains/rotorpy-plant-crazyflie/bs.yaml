# bs gains tuned by the robust protocol (GA, fitness eq. 35 over basic, uncertainty, payload, noise, wind; noise seeds 1-1; vehicle rotorpy:crazyflie, trajectory square)
# command: rmfc tune --plant rotorpy --controller bs --vehicle crazyflie --workers 2 --duration 20 --generations 4 --population 8 --scenarios basic uncertainty payload noise wind --seeds 1 --out config/gains/rotorpy-plant-crazyflie/bs.yaml --overwrite
# seed 1, 4 generations x 8, 20 s's horizon, 688 s wall on 2 workers
# best fitness per generation: 0.007501, 0.007485, 0.007485, 0.007485
bs:
  a1: [4.129127539, 3.358122912, 6.836117319, 3.556223705, 2.360581047, 2.195980565]
  a2: [3.285775271, 2.514394559, 5.840767491, 3.986498008, 4.871359091, 2.543332959]
tuned:
  plant: rotorpy
  vehicle: rotorpy:crazyflie
  trajectory: square
  duration: 20.0
  scenarios: [basic, uncertainty, payload, noise, wind]
  seeds: 1
options: {command_filter_wn: 60.0, window_position: 31, window_attitude: 11}
