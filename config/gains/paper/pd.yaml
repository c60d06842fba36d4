# The worked example law of docs/extending.md (rmfc_ros/core/control/laws/pd.py), hand-set: position
# poles near 2-3 rad/s, attitude about 12 rad/s, both damped about 0.8.
pd:
  kp: [6.0, 6.0, 8.0, 150.0, 150.0, 40.0]
  kd: [4.0, 4.0, 5.0, 22.0, 22.0, 10.0]
options:
  command_filter_wn: 60.0
