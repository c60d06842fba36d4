# ibs gains tuned by the robust protocol (GA, fitness eq. 35 over basic, uncertainty, payload, noise, wind; noise seeds 1-3; vehicle crazyflie, trajectory square)
# command: rmfc tune --controller ibs --vehicle crazyflie --gains config/gains/robust-rotorpy-crazyflie/ibs.yaml --workers 2 --scenarios basic uncertainty payload noise wind --seeds 3 --out config/gains/robust-crazyflie/ibs.yaml --overwrite
# seed 1, 12 generations x 24, the trajectory's horizon, 93 s wall on 2 workers
# best fitness per generation: 0.009926, 0.009926, 0.006309, 0.005424, 0.005043, 0.004990, 0.004328, 0.003913, 0.003786, 0.003572, 0.003408, 0.003216
ibs:
  c1: [2.7456898, 2.318904257, 3.966251281, 4.42216215, 6.345787442, 5.874104377]
  c2: [2.372787179, 2.502994245, 5.423196281, 6.224535181, 4.364187465, 5.02213356]
  lam: [2.19455045, 3.538702035, 4.470857729, 1.528956237, 1.853879003, 1.234027766]
  chi_max: [2.0, 2.0, 2.0, 0.5, 0.5, 0.5]
tuned:
  plant: paper
  vehicle: crazyflie
  trajectory: square
  duration: 0.0
  scenarios: [basic, uncertainty, payload, noise, wind]
  seeds: 3
options: {command_filter_wn: 60.0}
