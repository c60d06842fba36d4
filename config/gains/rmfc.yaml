# R-MFC gains: order (x, y, z, phi, theta, psi), acceleration level (READING.md "Gains").
# Table 2 of the paper; kappa = 0 (time-aligned estimator, READING.md).
rmfc:
  K_ES: [23.33, 22.19, 21.77, 18.77, 20.672, 19.16]
  K_DI: [5.05, 4.86, 4.99, 4.51, 5.0, 4.58]
  kappa: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
