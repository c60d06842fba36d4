# se3: Lee, Leok & McClamroch's geometric controller, untuned defaults at acceleration
# level (Table 2's K_ES, K_DI); not yet tuned by the GA. The command filter smooths the
# desired body rates differenced from R_d.
se3:
  k_x: [23.33, 22.19, 21.77]
  k_v: [5.05, 4.86, 4.99]
  k_R: [18.77, 20.672, 19.16]
  k_W: [4.51, 5.00, 4.58]
options:
  command_filter_wn: 60.0
