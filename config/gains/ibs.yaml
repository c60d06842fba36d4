# ibs gains tuned by the robust protocol (GA, fitness eq. 35 over basic, uncertainty, payload, noise, wind; noise seeds 1-3; vehicle ardrone, trajectory square)
# command: rmfc tune --controller ibs --workers 2 --scenarios basic uncertainty payload noise wind --seeds 3 --out config/gains/ibs.yaml
# seed 1, 12 generations x 24, the trajectory's horizon, 108 s wall on 2 workers
# best fitness per generation: 0.000778, 0.000728, 0.000720, 0.000692, 0.000692, 0.000648, 0.000628, 0.000622, 0.000612, 0.000607, 0.000590, 0.000590
ibs:
  c1: [4.478205489, 5.7668187, 6.351437071, 5.425654639, 6.0852262, 3.509036307]
  c2: [4.878224108, 6.627250903, 6.191767169, 6.323171673, 5.520168227, 3.095232737]
  lam: [3.031695761, 4.552878197, 4.269789388, 2.252348233, 1.630706671, 1.766720316]
  chi_max: [2.0, 2.0, 2.0, 0.5, 0.5, 0.5]
tuned: {plant: paper, vehicle: ardrone, trajectory: square, duration: 0.0, scenarios: [basic, uncertainty, payload, noise, wind], seeds: 3}
options: {command_filter_wn: 60.0}
