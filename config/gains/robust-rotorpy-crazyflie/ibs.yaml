# ibs gains tuned by the robust protocol (GA, fitness eq. 35 over basic, uncertainty, payload, noise, wind; noise seeds 1-3; vehicle rotorpy:crazyflie, trajectory square)
# command: rmfc tune --controller ibs --vehicle rotorpy:crazyflie --workers 2 --scenarios basic uncertainty payload noise wind --seeds 3 --out config/gains/robust-rotorpy-crazyflie/ibs.yaml --overwrite
# seed 1, 12 generations x 24, the trajectory's horizon, 151 s wall on 2 workers
# best fitness per generation: 142.858594, 142.858345, 142.858292, 142.858262, 142.858244, 142.858149, 142.858097, 142.858097, 142.858094, 142.858068, 142.858053, 142.858005
ibs:
  c1: [3.884243117, 3.724452447, 6.032039725, 4.022291401, 6.652969262, 5.541003453]
  c2: [2.452302314, 2.612849093, 6.683546927, 5.700394976, 4.083975569, 4.376361556]
  lam: [4.23637759, 4.059678514, 4.480925636, 2.478323717, 2.295351878, 1.707716044]
  chi_max: [2.0, 2.0, 2.0, 0.5, 0.5, 0.5]
tuned:
  plant: paper
  vehicle: rotorpy:crazyflie
  trajectory: square
  duration: 0.0
  scenarios: [basic, uncertainty, payload, noise, wind]
  seeds: 3
options: {command_filter_wn: 60.0}
