# Beyond the paper, a case no gains were tuned on: the controller's inertias are twice the
# true ones (the opposite error of `uncertainty`, where they are half).
name: inertia_over
description: controller model inertia = 2 x true
model_inertia_factor: 2.0
