# Beyond the paper, a case no gains were tuned on: eq. (37)'s noise at Nc = 0.05.
name: noise5
description: biased uniform noise Nc = 0.05 on position and angles
seed: 1
noise:
  amplitude: 0.05
