# bs gains tuned by the paper's protocol (GA on basic, fitness eq. 35)
# command: rmfc tune --controller bs --workers 2
# seed 1, 12 generations x 24, 40 s horizon, 111 s wall on 2 workers
# best fitness per generation: 0.000011, 0.000010, 0.000010, 0.000008, 0.000008, 0.000008, 0.000008, 0.000007, 0.000007, 0.000007, 0.000006, 0.000006
bs:
  a1: [5.53685359, 6.440339375, 4.555752738, 6.15242578, 4.752675601, 3.625960411]
  a2: [6.351579584, 5.746510097, 5.2991187, 5.376096168, 6.380290804, 2.71958886]
options:
  command_filter_wn: 60.0
  window_position: 31
  window_attitude: 11
