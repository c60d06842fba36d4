# indi gains tuned by the robust protocol (GA, fitness eq. 35 over basic, uncertainty, payload, noise, wind; noise seeds 1-3; vehicle f450, trajectory square)
# command: rmfc tune --controller indi --vehicle f450 --gains config/gains/robust-crazyflie/indi.yaml --workers 2 --scenarios basic uncertainty payload noise wind --seeds 3 --out config/gains/robust-f450/indi.yaml --overwrite
# seed 1, 12 generations x 24, the trajectory's horizon, 505 s wall on 2 workers
# best fitness per generation: 0.014111, 0.010084, 0.008065, 0.008065, 0.006566, 0.006566, 0.006566, 0.006566, 0.005879, 0.005879, 0.005443, 0.005443
indi:
  k_p: [11.665, 11.095, 21.202965694, 10.285692406, 10.336, 13.414792063]
  k_d: [3.354252589, 5.037499416, 5.175973796, 6.58808678, 6.54958412, 2.873259096]
  filter_wn: [30.0]
  filter_zeta: [0.55]
tuned:
  plant: paper
  vehicle: f450
  trajectory: square
  duration: 0.0
  scenarios: [basic, uncertainty, payload, noise, wind]
  seeds: 3
options: {command_filter_wn: 60.0}
