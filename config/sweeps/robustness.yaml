# A robustness study: every registered law in four scenarios, 250 flights a cell with the
# flying mass, the true inertia (the controller keeps the nominal one) and the pose noise
# drawn per flight. 4 x 4 x 250 = 4000 flights of 40 s.
controllers: [rmfc, mfc, bs, pd]
scenarios: [basic, payload, noise, wind]
runs: 250
seed: 11
distributions:
  mass_factor: {uniform: [0.8, 1.5]}
  inertia_factor: {uniform: [0.7, 1.3]}
  noise_amplitude: {uniform: [0.0, 0.01]}
