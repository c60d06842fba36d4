# rmfc gains tuned by the robust protocol (GA, fitness eq. 35 over basic, uncertainty, payload, noise, wind; noise seeds 1-1; vehicle rotorpy:crazyflie, trajectory square)
# command: rmfc tune --plant rotorpy --controller rmfc --vehicle crazyflie --workers 2 --duration 20 --generations 4 --population 8 --scenarios basic uncertainty payload noise wind --seeds 1 --out config/gains/rotorpy-plant-crazyflie/rmfc.yaml --overwrite
# seed 1, 4 generations x 8, 20 s's horizon, 482 s wall on 2 workers
# best fitness per generation: 0.004040, 0.003932, 0.003932, 0.003932
# distance from Table 2: mean |relative difference| 45.5%, max 50.0%
rmfc:
  K_ES: [11.665, 11.204147284, 11.330005371, 9.41905482, 11.081663167, 9.58]
  K_DI: [2.832267047, 2.996691183, 3.981923894, 2.267126081, 2.5, 2.294313616]
  kappa: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
tuned:
  plant: rotorpy
  vehicle: rotorpy:crazyflie
  trajectory: square
  duration: 20.0
  scenarios: [basic, uncertainty, payload, noise, wind]
  seeds: 1
options: {command_filter_wn: 60.0, window_position: 31, window_attitude: 11}
