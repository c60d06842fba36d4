# Parameter uncertainty: the controller's inertias are 50 % of the plant's (READING.md).
# The nominal model has no aerodynamic coefficients, so the inertia is what it gets wrong.
name: uncertainty
description: controller model inertia = 0.5 x true
model_inertia_factor: 0.5
