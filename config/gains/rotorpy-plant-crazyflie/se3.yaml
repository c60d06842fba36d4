# se3 gains tuned by the robust protocol (GA, fitness eq. 35 over basic, uncertainty, payload, noise, wind; noise seeds 1-1; vehicle rotorpy:crazyflie, trajectory square)
# command: rmfc tune --plant rotorpy --controller se3 --vehicle crazyflie --workers 2 --duration 20 --generations 4 --population 8 --scenarios basic uncertainty payload noise wind --seeds 1 --out config/gains/rotorpy-plant-crazyflie/se3.yaml --overwrite
# seed 1, 4 generations x 8, 20 s's horizon, 974 s wall on 2 workers
# best fitness per generation: 0.005527, 0.005518, 0.005518, 0.005518
# published gains (RotorPy 3.0.0 SE3Control with crazyflie_params) in the first population: fitness 0.025674
se3:
  k_x: [30.079127252, 21.234691409, 32.655]
  k_v: [3.594283343, 5.727778354, 13.04397255]
  k_R: [79.192717932, 103.289729791, 20.870389233]
  k_W: [57.238630254, 72.695067632, 56.456611004]
tuned:
  plant: rotorpy
  vehicle: rotorpy:crazyflie
  trajectory: square
  duration: 20.0
  scenarios: [basic, uncertainty, payload, noise, wind]
  seeds: 1
options: {command_filter_wn: 60.0}
