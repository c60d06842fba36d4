# ibs: integral backstepping, untuned defaults (c1 = c2 = sqrt(K_ES - 1) of Table 2, the
# integral gains and bounds hand-set); not yet tuned by the GA.
ibs:
  c1: [4.725463, 4.60326, 4.557412, 4.215448, 4.435313, 4.261455]
  c2: [4.725463, 4.60326, 4.557412, 4.215448, 4.435313, 4.261455]
  lam: [4.0, 4.0, 4.0, 2.0, 2.0, 2.0]
  chi_max: [2.0, 2.0, 2.0, 0.5, 0.5, 0.5]
options:
  command_filter_wn: 60.0
