# Backstepping gains a1, a2 per channel: order (x, y, z, phi, theta, psi), acceleration level (READING.md "Gains").
# Untuned default: a1 = a2 = sqrt(K_ES - 1) of Table 2 (R-MFC's natural frequency).
bs:
  a1: [4.725463, 4.60326, 4.557412, 4.215448, 4.435313, 4.261455]
  a2: [4.725463, 4.60326, 4.557412, 4.215448, 4.435313, 4.261455]
