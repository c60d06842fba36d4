# Sensor noise, eq. (37): q_measured = q + Nc rand(.) on position [m] and angles [rad],
# rand uniform on [0, 1). Nc is not given by the paper; 0.02 fits Table 3's ISE increases.
name: noise
description: biased uniform noise Nc = 0.02 on position and angles
seed: 1
noise:
  amplitude: 0.02
