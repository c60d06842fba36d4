# se3 gains tuned by the robust protocol (GA, fitness eq. 35 over basic, uncertainty, payload, noise, wind; noise seeds 1-3; vehicle f450, trajectory square)
# command: rmfc tune --controller se3 --vehicle f450 --gains config/gains/robust-crazyflie/se3.yaml --workers 2 --scenarios basic uncertainty payload noise wind --seeds 3 --out config/gains/robust-f450/se3.yaml --overwrite
# seed 1, 12 generations x 24, the trajectory's horizon, 553 s wall on 2 workers
# best fitness per generation: 142.863865, 142.863865, 142.863566, 142.863392, 142.863366, 142.863144, 142.863057, 142.862976, 142.862887, 142.862741, 0.047787, 0.047787
se3:
  k_x: [12.120502728, 11.095, 32.496547763]
  k_v: [3.702632842, 3.320243414, 7.485]
  k_R: [27.237715551, 31.008, 13.368864289]
  k_W: [6.765, 7.5, 6.089198756]
tuned:
  plant: paper
  vehicle: f450
  trajectory: square
  duration: 0.0
  scenarios: [basic, uncertainty, payload, noise, wind]
  seeds: 3
options: {command_filter_wn: 60.0}
