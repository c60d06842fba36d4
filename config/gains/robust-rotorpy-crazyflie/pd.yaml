# pd gains tuned by the robust protocol (GA, fitness eq. 35 over basic, uncertainty, payload, noise, wind; noise seeds 1-3; vehicle rotorpy:crazyflie, trajectory square)
# command: rmfc tune --controller pd --vehicle rotorpy:crazyflie --workers 2 --scenarios basic uncertainty payload noise wind --seeds 3 --out config/gains/robust-rotorpy-crazyflie/pd.yaml --overwrite
# seed 1, 12 generations x 24, the trajectory's horizon, 160 s wall on 2 workers
# best fitness per generation: 0.047005, 0.045727, 0.037210, 0.035164, 0.035164, 0.033401, 0.033401, 0.033401, 0.029466, 0.029466, 0.029466, 0.028533
pd:
  kp: [7.005204554, 6.45956855, 11.546128571, 109.240169338, 102.906039636, 41.910719946]
  kd: [4.066114682, 4.124304492, 5.803665872, 26.932603378, 27.048916627, 9.57762451]
tuned:
  plant: paper
  vehicle: rotorpy:crazyflie
  trajectory: square
  duration: 0.0
  scenarios: [basic, uncertainty, payload, noise, wind]
  seeds: 3
options: {command_filter_wn: 60.0}
