# Beyond the paper: Dryden turbulence (light, W20 = 7.7 m/s) in a 3 m/s steady wind,
# noise on position, angles, velocity and body rates, and a one-sample measurement delay.
name: gusty
description: Dryden turbulence in a 3 m/s wind, full-state noise, 10 ms delay
seed: 1
turbulence:
  w20: 7.7
  altitude: 2.0
  mean_wind: [3.0, 0.0, 0.0]
noise:
  amplitude: 0.005
  velocity: 0.02
  rates: 0.01
  distribution: normal
delay:
  samples: 1
