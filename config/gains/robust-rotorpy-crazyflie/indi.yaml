# indi gains tuned by the robust protocol (GA, fitness eq. 35 over basic, uncertainty, payload, noise, wind; noise seeds 1-3; vehicle rotorpy:crazyflie, trajectory square)
# command: rmfc tune --controller indi --vehicle rotorpy:crazyflie --workers 2 --scenarios basic uncertainty payload noise wind --seeds 3 --out config/gains/robust-rotorpy-crazyflie/indi.yaml --overwrite
# seed 1, 12 generations x 24, the trajectory's horizon, 132 s wall on 2 workers
# best fitness per generation: 285.715485, 285.715443, 285.715308, 285.715272, 285.715272, 285.715241, 285.715224, 144.570876, 144.147950, 144.107486, 143.115331, 142.992275
indi:
  k_p: [17.178280419, 18.717886819, 22.973834502, 10.345269616, 10.72898938, 10.062749036]
  k_d: [4.738763029, 6.366865251, 6.878581126, 6.688037646, 7.441201476, 3.890273989]
  filter_wn: [30.0]
  filter_zeta: [0.55]
tuned:
  plant: paper
  vehicle: rotorpy:crazyflie
  trajectory: square
  duration: 0.0
  scenarios: [basic, uncertainty, payload, noise, wind]
  seeds: 3
options: {command_filter_wn: 60.0}
