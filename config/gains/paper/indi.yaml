# indi: incremental nonlinear dynamic inversion, untuned defaults (Table 2's K_ES, K_DI);
# the measured accelerations and the applied inputs pass the same 2nd-order low-pass.
indi:
  k_p: [23.33, 22.19, 21.77, 18.77, 20.672, 19.16]
  k_d: [5.05, 4.86, 4.99, 4.51, 5.00, 4.58]
  filter_wn: [30.0]
  filter_zeta: [0.55]
options:
  command_filter_wn: 60.0
