# indi gains tuned by the robust protocol (GA, fitness eq. 35 over basic, uncertainty, payload, noise, wind; noise seeds 1-3; vehicle rotorpy:crazyflie, trajectory square)
# command: rmfc tune --controller indi --vehicle rotorpy:crazyflie --workers 2 --scenarios basic uncertainty payload noise wind --seeds 3 --out config/gains/robust-rotorpy-crazyflie/indi.yaml --overwrite
# seed 1, 12 generations x 24, the trajectory's horizon, 151 s wall on 2 workers
# best fitness per generation: 857.142885, 857.142883, 857.142883, 857.142882, 857.142882, 857.142882, 857.142881, 857.142881, 857.142881, 857.142880, 857.142880, 857.142880
indi:
  k_p: [24.565411774, 23.329501885, 23.605935848, 18.247857646, 13.189650274, 16.921127698]
  k_d: [4.925158348, 5.269310313, 6.974182042, 5.939952356, 6.257768879, 4.03353257]
  filter_wn: [30.0]
  filter_zeta: [0.55]
tuned:
  plant: paper
  vehicle: rotorpy:crazyflie
  trajectory: square
  duration: 0.0
  scenarios: [basic, uncertainty, payload, noise, wind]
  seeds: 3
options: {command_filter_wn: 60.0}
