# rmfc gains tuned by the robust protocol (GA, fitness eq. 35 over basic, uncertainty, payload, noise, wind; noise seeds 1-3; vehicle crazyflie, trajectory square)
# command: rmfc tune --controller rmfc --vehicle crazyflie --gains config/gains/robust-rotorpy-crazyflie/rmfc.yaml --workers 2 --scenarios basic uncertainty payload noise wind --seeds 3 --out config/gains/robust-crazyflie/rmfc.yaml --overwrite
# seed 1, 12 generations x 24, the trajectory's horizon, 125 s wall on 2 workers
# best fitness per generation: 0.006454, 0.006454, 0.006237, 0.006237, 0.006237, 0.006172, 0.006172, 0.006172, 0.006169, 0.006140, 0.006083, 0.005997
# distance from Table 2: mean |relative difference| 47.7%, max 50.0%
rmfc:
  K_ES: [11.665, 11.095, 10.885, 9.385, 10.336, 9.676254816]
  K_DI: [2.525, 2.472563563, 3.830156677, 2.255, 2.5, 2.29]
  kappa: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
tuned:
  plant: paper
  vehicle: crazyflie
  trajectory: square
  duration: 0.0
  scenarios: [basic, uncertainty, payload, noise, wind]
  seeds: 3
options: {command_filter_wn: 60.0, window_position: 31, window_attitude: 11}
