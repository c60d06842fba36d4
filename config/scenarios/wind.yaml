# Wind gust, eq. (38): the same acceleration on x, y, z for 10 < t <= 30 s. The z sign
# is a choice: only -1 (the gust lifts) reproduces Table 3's ISCI drop (READING.md).
name: wind
description: eq. (38) gust on x, y, z for 10 < t <= 30 s
wind:
  t_start: 10.0
  t_end: 30.0
  t_ref: 30.0
  amplitudes: [0.8, 0.4, 0.08, 0.056]
  periods: [31.0, 7.0, 2.0, 11.0]
  axis_sign: [1.0, 1.0, -1.0]
