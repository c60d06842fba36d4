# pd gains tuned by the robust protocol (GA, fitness eq. 35 over basic, uncertainty, payload, noise, wind; noise seeds 1-3; vehicle f450, trajectory square)
# command: rmfc tune --controller pd --vehicle f450 --workers 2 --scenarios basic uncertainty payload noise wind --seeds 3 --out config/gains/robust-f450/pd.yaml --overwrite
# seed 1, 12 generations x 24, the trajectory's horizon, 96 s wall on 2 workers
# best fitness per generation: 0.035578, 0.033304, 0.028799, 0.027500, 0.027212, 0.027212, 0.027179, 0.027179, 0.026950, 0.026532, 0.026532, 0.026470
pd:
  kp: [6.091694766, 6.883669407, 12.0, 159.051565845, 108.843799049, 30.005528179]
  kd: [4.419212315, 4.728813593, 5.284102444, 21.751108768, 26.383649148, 9.223115952]
tuned:
  plant: paper
  vehicle: f450
  trajectory: square
  duration: 0.0
  scenarios: [basic, uncertainty, payload, noise, wind]
  seeds: 3
options: {command_filter_wn: 60.0}
