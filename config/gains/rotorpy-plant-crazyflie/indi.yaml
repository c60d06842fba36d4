# indi gains tuned by the robust protocol (GA, fitness eq. 35 over basic, uncertainty, payload, noise, wind; noise seeds 1-1; vehicle rotorpy:crazyflie, trajectory square)
# command: rmfc tune --plant rotorpy --controller indi --vehicle crazyflie --workers 2 --duration 20 --generations 4 --population 8 --scenarios basic uncertainty payload noise wind --seeds 1 --out config/gains/rotorpy-plant-crazyflie/indi.yaml --overwrite
# seed 1, 4 generations x 8, 20 s's horizon, 477 s wall on 2 workers
# best fitness per generation: 200.001228, 200.001211, 200.001211, 200.001211
indi:
  k_p: [13.479665713, 18.96423774, 24.005307972, 9.385, 10.784774493, 9.895324305]
  k_d: [4.74112732, 7.23890112, 6.964963557, 6.733642513, 7.461525381, 3.875204517]
  filter_wn: [30.0]
  filter_zeta: [0.55]
tuned:
  plant: rotorpy
  vehicle: rotorpy:crazyflie
  trajectory: square
  duration: 20.0
  scenarios: [basic, uncertainty, payload, noise, wind]
  seeds: 1
options: {command_filter_wn: 60.0}
