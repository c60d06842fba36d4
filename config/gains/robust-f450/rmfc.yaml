# rmfc gains tuned by the robust protocol (GA, fitness eq. 35 over basic, uncertainty, payload, noise, wind; noise seeds 1-3; vehicle f450, trajectory square)
# command: rmfc tune --controller rmfc --vehicle f450 --gains config/gains/robust-crazyflie/rmfc.yaml --workers 2 --scenarios basic uncertainty payload noise wind --seeds 3 --out config/gains/robust-f450/rmfc.yaml --overwrite
# seed 1, 12 generations x 24, the trajectory's horizon, 303 s wall on 2 workers
# best fitness per generation: 428.572206, 285.718735, 285.718319, 285.718319, 285.718319, 285.718319, 285.718319, 285.718319, 285.718319, 285.718319, 285.718319, 285.718319
# distance from Table 2: mean |relative difference| 42.2%, max 50.0%
rmfc:
  K_ES: [11.70060143, 11.578555837, 13.023961103, 10.292261181, 10.336, 9.58]
  K_DI: [2.525, 3.079473379, 4.844050485, 2.255, 3.01421921, 2.568957275]
  kappa: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
tuned:
  plant: paper
  vehicle: f450
  trajectory: square
  duration: 0.0
  scenarios: [basic, uncertainty, payload, noise, wind]
  seeds: 3
options: {command_filter_wn: 60.0, window_position: 31, window_attitude: 11}
