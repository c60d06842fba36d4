# indi gains tuned by the robust protocol (GA, fitness eq. 35 over basic, uncertainty, payload, noise, wind; noise seeds 1-3; vehicle crazyflie, trajectory square)
# command: rmfc tune --controller indi --vehicle crazyflie --gains config/gains/robust-rotorpy-crazyflie/indi.yaml --workers 2 --scenarios basic uncertainty payload noise wind --seeds 3 --out config/gains/robust-crazyflie/indi.yaml --overwrite
# seed 1, 12 generations x 24, the trajectory's horizon, 94 s wall on 2 workers
# best fitness per generation: 285.715376, 285.715336, 285.715241, 143.742476, 142.863783, 142.863783, 142.861264, 142.860125, 142.859239, 142.859147, 142.858648, 142.858648
indi:
  k_p: [15.447520918, 13.2185675, 25.951267139, 14.759421902, 10.336, 17.198437639]
  k_d: [3.993867848, 6.007608485, 6.238766043, 6.751734792, 7.49492699, 2.29]
  filter_wn: [30.0]
  filter_zeta: [0.55]
tuned:
  plant: paper
  vehicle: crazyflie
  trajectory: square
  duration: 0.0
  scenarios: [basic, uncertainty, payload, noise, wind]
  seeds: 3
options: {command_filter_wn: 60.0}
