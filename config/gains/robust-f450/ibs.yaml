# ibs gains tuned by the robust protocol (GA, fitness eq. 35 over basic, uncertainty, payload, noise, wind; noise seeds 1-3; vehicle f450, trajectory square)
# command: rmfc tune --controller ibs --vehicle f450 --workers 2 --scenarios basic uncertainty payload noise wind --seeds 3 --out config/gains/robust-f450/ibs.yaml --overwrite
# seed 1, 12 generations x 24, the trajectory's horizon, 114 s wall on 2 workers
# best fitness per generation: 0.002556, 0.002168, 0.002038, 0.001988, 0.001915, 0.001799, 0.001795, 0.001751, 0.001723, 0.001686, 0.001634, 0.001567
ibs:
  c1: [5.162701557, 3.312975868, 3.429916786, 5.075081307, 5.880746223, 3.802940464]
  c2: [3.033838128, 3.202050978, 5.393502236, 6.263678189, 5.078221401, 3.21633466]
  lam: [2.859433981, 3.651730503, 4.637521452, 1.704306273, 2.007374138, 1.679182867]
  chi_max: [2.0, 2.0, 2.0, 0.5, 0.5, 0.5]
tuned:
  plant: paper
  vehicle: f450
  trajectory: square
  duration: 0.0
  scenarios: [basic, uncertainty, payload, noise, wind]
  seeds: 3
options: {command_filter_wn: 60.0}
