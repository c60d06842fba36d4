# MFC (iPD) gains: order (x, y, z, phi, theta, psi), acceleration level (READING.md "Gains").
# Untuned default: Table 2's PD gains; alpha omitted = Bc (1/m, 1/I) of the nominal model.
mfc:
  K_P: [23.33, 22.19, 21.77, 18.77, 20.672, 19.16]
  K_D: [5.05, 4.86, 4.99, 4.51, 5.0, 4.58]
