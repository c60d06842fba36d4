# pd gains tuned by the robust protocol (GA, fitness eq. 35 over basic, uncertainty, payload, noise, wind; noise seeds 1-3; vehicle crazyflie, trajectory square)
# command: rmfc tune --controller pd --vehicle crazyflie --gains config/gains/robust-rotorpy-crazyflie/pd.yaml --workers 2 --scenarios basic uncertainty payload noise wind --seeds 3 --out config/gains/robust-crazyflie/pd.yaml --overwrite
# seed 1, 12 generations x 24, the trajectory's horizon, 87 s wall on 2 workers
# best fitness per generation: 0.025928, 0.025928, 0.025813, 0.025765, 0.025749, 0.025664, 0.025664, 0.025586, 0.025565, 0.025522, 0.025522, 0.025439
pd:
  kp: [9.0, 8.918856457, 12.0, 97.474474993, 86.071853324, 43.511737723]
  kd: [5.183349684, 3.593674052, 7.125859011, 30.000330216, 31.230604035, 11.017576838]
tuned:
  plant: paper
  vehicle: crazyflie
  trajectory: square
  duration: 0.0
  scenarios: [basic, uncertainty, payload, noise, wind]
  seeds: 3
options: {command_filter_wn: 60.0}
