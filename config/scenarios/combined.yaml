# Beyond the paper, a case no gains were tuned on: the payload, the eq. (38) gust and the
# eq. (37) noise at once.
name: combined
description: flying mass x 1.5, eq. (38) gust and noise Nc = 0.02 together
payload_mass_factor: 1.5
seed: 1
wind:
  amplitudes: [0.8, 0.4, 0.08, 0.056]
noise:
  amplitude: 0.02
