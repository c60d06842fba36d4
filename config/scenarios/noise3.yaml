# Beyond the paper, a case no gains were tuned on: eq. (37)'s noise at Nc = 0.03 (the
# paper's fits 0.02).
name: noise3
description: biased uniform noise Nc = 0.03 on position and angles
seed: 1
noise:
  amplitude: 0.03
