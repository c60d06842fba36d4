# Beyond the paper, a case no gains were tuned on: eq. (38)'s gust at twice its amplitude.
name: wind2
description: eq. (38) gust x 2 on x, y, z for 10 < t <= 30 s
wind:
  amplitudes: [1.6, 0.8, 0.16, 0.112]
