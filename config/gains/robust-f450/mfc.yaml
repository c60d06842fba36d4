# mfc gains tuned by the robust protocol (GA, fitness eq. 35 over basic, uncertainty, payload, noise, wind; noise seeds 1-3; vehicle f450, trajectory square)
# command: rmfc tune --controller mfc --vehicle f450 --workers 2 --scenarios basic uncertainty payload noise wind --seeds 3 --out config/gains/robust-f450/mfc.yaml --overwrite
# seed 1, 12 generations x 24, the trajectory's horizon, 344 s wall on 2 workers
# best fitness per generation: 857.142913, 571.428900, 571.428900, 571.428900, 571.428900, 571.428899, 571.428825, 571.428825, 571.428824, 571.428814, 571.428800, 571.428800
# the starting gains lost this vehicle: the first population also held them x (0.5, 0.625, 0.75, 0.875, 1.25, 1.5)
mfc:
  K_P: [25.727471891, 32.515429124, 27.85601691, 18.91685457, 28.090544144, 20.534646496]
  K_D: [6.036919162, 5.719958042, 7.196322667, 5.969281493, 5.684388515, 4.650323987]
  alpha_scale: [1.343495269, 1.078426045, 0.596534858, 1.279090972, 1.101576775, 0.605776749]
tuned:
  plant: paper
  vehicle: f450
  trajectory: square
  duration: 0.0
  scenarios: [basic, uncertainty, payload, noise, wind]
  seeds: 3
options: {command_filter_wn: 60.0, window_position: 31, window_attitude: 11}
