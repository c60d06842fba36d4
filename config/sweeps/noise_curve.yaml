# The noise-robustness curves: ISE against eq. 37's Nc (0 to 3x the paper's level),
# every law with its robust gains, 100 flights each on the basic scenario
# (ise_vs_noise_amplitude.png).
controllers: [rmfc, mfc, bs, se3, ibs, indi, pd]
scenarios: [basic]
runs: 100
seed: 37
gains: ../gains
distributions:
  noise_amplitude: {uniform: [0.0, 0.06]}
