# se3 gains tuned by the robust protocol (GA, fitness eq. 35 over basic, uncertainty, payload, noise, wind; noise seeds 1-3; vehicle rotorpy:crazyflie, trajectory square)
# command: rmfc tune --controller se3 --vehicle rotorpy:crazyflie --workers 2 --scenarios basic uncertainty payload noise wind --seeds 3 --out config/gains/robust-rotorpy-crazyflie/se3.yaml --overwrite
# seed 1, 12 generations x 24, the trajectory's horizon, 178 s wall on 2 workers
# best fitness per generation: 0.007084, 0.007084, 0.006814, 0.006535, 0.006529, 0.005310, 0.005310, 0.005310, 0.004925, 0.004925, 0.004925, 0.004817
# published gains (RotorPy 3.0.0 SE3Control with crazyflie_params) in the first population: fitness 0.018176
se3:
  k_x: [28.424620178, 19.97394067, 30.980736783]
  k_v: [3.69537783, 3.61092459, 10.442008591]
  k_R: [115.809026245, 144.963087784, 18.221118708]
  k_W: [50.921441501, 58.625273067, 50.240384993]
tuned:
  plant: paper
  vehicle: rotorpy:crazyflie
  trajectory: square
  duration: 0.0
  scenarios: [basic, uncertainty, payload, noise, wind]
  seeds: 3
options: {command_filter_wn: 60.0}
