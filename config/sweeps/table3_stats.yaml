# Table 3 with statistics: every law in the paper's five scenarios, 20 flights a cell,
# the same 20 for every law (paired): the flying mass and the true inertia drawn within
# +-10 % (the controller keeps its nominal model), a noise seed per flight.
controllers: [rmfc, mfc, bs, se3, ibs, indi, pd]
scenarios: [basic, uncertainty, payload, noise, wind]
runs: 20
seed: 2017
distributions:
  mass_factor: {uniform: [0.9, 1.1]}
  inertia_factor: {uniform: [0.9, 1.1]}
