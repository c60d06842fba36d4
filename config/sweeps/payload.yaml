# The issue's example sweep: flying mass drawn uniformly in 1.2-1.8 x, R-MFC against BS.
controllers: [rmfc, bs]
scenarios: [payload]
runs: 40
seed: 7
distributions:
  mass_factor: {uniform: [1.2, 1.8]}
