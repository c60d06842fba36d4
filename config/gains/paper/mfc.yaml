# mfc gains tuned by the paper's protocol (GA on basic, fitness eq. 35)
# command: rmfc tune --controller mfc --workers 2
# seed 1, 12 generations x 24, 40 s horizon, 133 s wall on 2 workers
# best fitness per generation: 0.000009, 0.000009, 0.000009, 0.000008, 0.000008, 0.000008, 0.000008, 0.000008, 0.000008, 0.000008, 0.000007, 0.000007
mfc:
  K_P: [26.112884242, 23.980995826, 24.489448942, 16.899194221, 21.82694099, 23.984615141]
  K_D: [6.264057532, 5.237197782, 7.070784602, 5.364135575, 6.536879378, 4.219772955]
  # alpha as multiples of Bc (1/m, 1/I of the vehicle): the tuned 1.953652097 kg^-1 and
  # (379.27, 287.72, 173.83) kg^-1 m^-2 of the AR.Drone, divided by its Bc
  alpha_scale: [0.838116749613, 0.838116749613, 0.838116749613, 0.834400251194, 0.834400251195, 0.834400251197]
options:
  command_filter_wn: 60.0
  window_position: 31
  window_attitude: 11
