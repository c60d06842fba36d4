# ibs gains tuned by the robust protocol (GA, fitness eq. 35 over basic, uncertainty, payload, noise, wind; noise seeds 1-1; vehicle rotorpy:crazyflie, trajectory square)
# command: rmfc tune --plant rotorpy --controller ibs --vehicle crazyflie --workers 2 --duration 20 --generations 4 --population 8 --scenarios basic uncertainty payload noise wind --seeds 1 --out config/gains/rotorpy-plant-crazyflie/ibs.yaml --overwrite
# seed 1, 4 generations x 8, 20 s's horizon, 435 s wall on 2 workers
# best fitness per generation: 0.004536, 0.004123, 0.003957, 0.003957
ibs:
  c1: [3.21902955, 2.79754252, 4.320069108, 4.355950481, 6.652969262, 5.207128911]
  c2: [2.36273147, 2.683714259, 6.639122774, 5.339923009, 3.967851031, 4.330083676]
  lam: [3.964321506, 2.869582639, 4.8961865, 2.346440022, 2.019342233, 1.221444408]
  chi_max: [2.0, 2.0, 2.0, 0.5, 0.5, 0.5]
tuned:
  plant: rotorpy
  vehicle: rotorpy:crazyflie
  trajectory: square
  duration: 20.0
  scenarios: [basic, uncertainty, payload, noise, wind]
  seeds: 1
options: {command_filter_wn: 60.0}
