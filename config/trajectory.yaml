# trajectory_node parameters (keyed /** for namespaced vehicles; the declared defaults).
/**:
  ros__parameters:
    trajectory: square         # a kind (square, circle, figure8, helix, waypoints, samples),
                               # a preset (config/trajectories/*.yaml) or a .yaml / .csv file
