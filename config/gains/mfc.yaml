# mfc gains tuned by the robust protocol (GA, fitness eq. 35 over basic, uncertainty, payload, noise, wind; noise seeds 1-3; vehicle ardrone, trajectory square)
# command: rmfc tune --controller mfc --workers 2 --scenarios basic uncertainty payload noise wind --seeds 3 --out config/gains/mfc.yaml
# seed 1, 12 generations x 24, the trajectory's horizon, 102 s wall on 2 workers
# best fitness per generation: 0.000673, 0.000533, 0.000490, 0.000474, 0.000465, 0.000433, 0.000432, 0.000432, 0.000416, 0.000413, 0.000410, 0.000400
mfc:
  K_P: [16.539205291, 20.495013387, 23.210288511, 17.640467238, 24.483064574, 25.822229562]
  K_D: [7.233249299, 5.954299131, 6.995792334, 6.495675858, 5.848596565, 3.409868747]
  alpha_scale: [0.997858597, 0.866700425, 0.733696864, 0.973523684, 1.002290277, 0.873237819]
tuned: {plant: paper, vehicle: ardrone, trajectory: square, duration: 0.0, scenarios: [basic, uncertainty, payload, noise, wind], seeds: 3}
options: {command_filter_wn: 60.0, window_position: 31, window_attitude: 11}
