trajectory_node:
  ros__parameters:
    step_duration: 5.0         # T of eq. 36 [s]
    side: 2.0                  # Lr of eq. 36 [m]
