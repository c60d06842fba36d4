# table3_stats.yaml with every law's gains from the one robust tuning protocol
# (config/gains/: the GA's fitness over the five scenarios, noise over 3 seeds).
controllers: [rmfc, mfc, bs, se3, ibs, indi, pd]
scenarios: [basic, uncertainty, payload, noise, wind]
runs: 20
seed: 2017
gains: ../gains
distributions:
  mass_factor: {uniform: [0.9, 1.1]}
  inertia_factor: {uniform: [0.9, 1.1]}
