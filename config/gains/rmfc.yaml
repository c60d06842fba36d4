# rmfc gains tuned by the robust protocol (GA, fitness eq. 35 over basic, uncertainty, payload, noise, wind; noise seeds 1-3; vehicle ardrone, trajectory square)
# command: rmfc tune --controller rmfc --workers 2 --scenarios basic uncertainty payload noise wind --seeds 3 --out config/gains/rmfc.yaml --overwrite
# seed 1, 12 generations x 24, the trajectory's horizon, 126 s wall on 2 workers
# best fitness per generation: 0.000453, 0.000452, 0.000444, 0.000444, 0.000442, 0.000441, 0.000433, 0.000430, 0.000427, 0.000427, 0.000420, 0.000420
# distance from Table 2: mean |relative difference| 35.8%, max 50.0%
# published gains (Bouzid et al., CCTA 2017, Table 2) in the first population: fitness 0.000685
rmfc:
  K_ES: [12.16972758, 18.552511936, 29.807373166, 21.481343282, 14.847803264, 12.867155598]
  K_DI: [7.489173461, 7.29, 7.182583699, 6.136120598, 7.373745117, 3.340280492]
  kappa: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
tuned:
  plant: paper
  vehicle: ardrone
  trajectory: square
  duration: 0.0
  scenarios: [basic, uncertainty, payload, noise, wind]
  seeds: 3
options: {command_filter_wn: 60.0, window_position: 31, window_attitude: 11}
