# bs gains tuned by the robust protocol (GA, fitness eq. 35 over basic, uncertainty, payload, noise, wind; noise seeds 1-3; vehicle f450, trajectory square)
# command: rmfc tune --controller bs --vehicle f450 --workers 2 --scenarios basic uncertainty payload noise wind --seeds 3 --out config/gains/robust-f450/bs.yaml --overwrite
# seed 1, 12 generations x 24, the trajectory's horizon, 92 s wall on 2 workers
# best fitness per generation: 0.009550, 0.009381, 0.007390, 0.007305, 0.006121, 0.005612, 0.005481, 0.004659, 0.004551, 0.004551, 0.004433, 0.004155
bs:
  a1: [4.508176803, 3.385314963, 6.605237728, 4.775241284, 4.884127061, 4.236689561]
  a2: [5.038043184, 4.870739556, 5.592421472, 4.56362212, 5.468194642, 2.74192756]
tuned:
  plant: paper
  vehicle: f450
  trajectory: square
  duration: 0.0
  scenarios: [basic, uncertainty, payload, noise, wind]
  seeds: 3
options: {command_filter_wn: 60.0, window_position: 31, window_attitude: 11}
