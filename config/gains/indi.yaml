# indi gains tuned by the robust protocol (GA, fitness eq. 35 over basic, uncertainty, payload, noise, wind; noise seeds 1-3; vehicle ardrone, trajectory square)
# command: rmfc tune --controller indi --workers 2 --scenarios basic uncertainty payload noise wind --seeds 3 --out config/gains/indi.yaml
# seed 1, 12 generations x 24, the trajectory's horizon, 116 s wall on 2 workers
# best fitness per generation: 0.000417, 0.000407, 0.000404, 0.000390, 0.000390, 0.000382, 0.000374, 0.000374, 0.000371, 0.000369, 0.000367, 0.000365
indi:
  k_p: [17.106248825, 25.00117958, 28.100591477, 15.549279866, 19.459318984, 16.527845943]
  k_d: [5.536177396, 6.612161183, 5.926691677, 6.059497207, 7.267671404, 2.890323301]
  filter_wn: [30.0]
  filter_zeta: [0.55]
tuned: {plant: paper, vehicle: ardrone, trajectory: square, duration: 0.0, scenarios: [basic, uncertainty, payload, noise, wind], seeds: 3}
options: {command_filter_wn: 60.0}
