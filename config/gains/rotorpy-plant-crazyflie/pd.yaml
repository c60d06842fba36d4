# pd gains tuned by the robust protocol (GA, fitness eq. 35 over basic, uncertainty, payload, noise, wind; noise seeds 1-1; vehicle rotorpy:crazyflie, trajectory square)
# command: rmfc tune --plant rotorpy --controller pd --vehicle crazyflie --workers 2 --duration 20 --generations 4 --population 8 --scenarios basic uncertainty payload noise wind --seeds 1 --out config/gains/rotorpy-plant-crazyflie/pd.yaml --overwrite
# seed 1, 4 generations x 8, 20 s's horizon, 426 s wall on 2 workers
# best fitness per generation: 0.036667, 0.036598, 0.036552, 0.036548
pd:
  kp: [7.67068419, 7.797289225, 12.0, 103.481310241, 90.925905227, 42.884689154]
  kd: [5.337148369, 3.242984541, 6.705649675, 32.252922177, 32.909076222, 11.298035987]
tuned:
  plant: rotorpy
  vehicle: rotorpy:crazyflie
  trajectory: square
  duration: 20.0
  scenarios: [basic, uncertainty, payload, noise, wind]
  seeds: 1
options: {command_filter_wn: 60.0}
