# rmfc gains tuned by the robust protocol (GA, fitness eq. 35 over basic, uncertainty, payload, noise, wind; noise seeds 1-3; vehicle rotorpy:crazyflie, trajectory square)
# command: rmfc tune --controller rmfc --vehicle rotorpy:crazyflie --workers 2 --scenarios basic uncertainty payload noise wind --seeds 3 --out config/gains/robust-rotorpy-crazyflie/rmfc.yaml --overwrite
# seed 1, 12 generations x 24, the trajectory's horizon, 185 s wall on 2 workers
# best fitness per generation: 142.914306, 142.914306, 0.038850, 0.023247, 0.023247, 0.017878, 0.013643, 0.012336, 0.009623, 0.009623, 0.009072, 0.008426
# distance from Table 2: mean |relative difference| 42.1%, max 50.0%
# the starting gains lost this vehicle: the first population also held them x (0.5, 0.625, 0.75, 0.875, 1.25, 1.5)
rmfc:
  K_ES: [11.665, 11.629419858, 11.565370596, 10.95610492, 11.520402396, 9.58]
  K_DI: [3.128098729, 3.541026069, 4.206230605, 2.274153916, 2.5, 2.532156621]
  kappa: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
tuned:
  plant: paper
  vehicle: rotorpy:crazyflie
  trajectory: square
  duration: 0.0
  scenarios: [basic, uncertainty, payload, noise, wind]
  seeds: 3
options: {command_filter_wn: 60.0, window_position: 31, window_attitude: 11}
