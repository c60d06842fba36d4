# rmfc gains tuned by the paper's protocol (GA on basic, fitness eq. 35)
# command: rmfc tune --controller rmfc --workers 2
# seed 1, 12 generations x 24, 40 s horizon, 141 s wall on 2 workers
# best fitness per generation: 0.000028, 0.000026, 0.000026, 0.000025, 0.000025, 0.000024, 0.000024, 0.000022, 0.000022, 0.000021, 0.000021, 0.000021
# distance from Table 2: mean |relative difference| 20.5%, max 50.0%
rmfc:
  K_ES: [22.127977584, 27.313904084, 21.315813393, 19.026493236, 18.478877968, 16.456581243]
  K_DI: [7.228672102, 7.251558452, 5.897520493, 5.775545342, 7.5, 4.516984897]
  kappa: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
options:
  command_filter_wn: 60.0
  window_position: 31
  window_attitude: 11
