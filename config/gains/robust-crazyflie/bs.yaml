# bs gains tuned by the robust protocol (GA, fitness eq. 35 over basic, uncertainty, payload, noise, wind; noise seeds 1-3; vehicle crazyflie, trajectory square)
# command: rmfc tune --controller bs --vehicle crazyflie --gains config/gains/robust-rotorpy-crazyflie/bs.yaml --workers 2 --scenarios basic uncertainty payload noise wind --seeds 3 --out config/gains/robust-crazyflie/bs.yaml --overwrite
# seed 1, 12 generations x 24, the trajectory's horizon, 89 s wall on 2 workers
# best fitness per generation: 0.006380, 0.006313, 0.006159, 0.006085, 0.006032, 0.005817, 0.005675, 0.005582, 0.005479, 0.005479, 0.005472, 0.005472
bs:
  a1: [4.134864198, 2.694972037, 6.836117319, 4.232140484, 2.217748379, 2.130727575]
  a2: [2.372722042, 2.812457044, 6.813636942, 4.398574395, 5.584281932, 2.389040108]
tuned:
  plant: paper
  vehicle: crazyflie
  trajectory: square
  duration: 0.0
  scenarios: [basic, uncertainty, payload, noise, wind]
  seeds: 3
options: {command_filter_wn: 60.0, window_position: 31, window_attitude: 11}
