# A fleet for `ros2 launch rmfc_ros fleet.launch.py fleet:=config/fleets/mixed.yaml`, listed
# as Crazyswarm2's crazyflies.yaml lists its robots. Per vehicle (all optional): vehicle,
# controller, trajectory, scenario, gains_file, noise_seed (else the launch's arguments),
# initial_position [m] (where its odom frame starts in world_frame, on /tf_static), enabled.
# The vehicles share one clock (the first leads) and one duration: the launch's, else the
# longest trajectory's.
world_frame: world
vehicles:
  uav1:
    vehicle: ardrone
    controller: rmfc
    trajectory: square
    initial_position: [0.0, 0.0, 0.0]
  uav2:
    vehicle: crazyflie
    controller: se3
    trajectory: figure8
    initial_position: [3.0, 0.0, 0.0]
  uav3:
    vehicle: f450
    controller: bs
    trajectory: circle
    initial_position: [0.0, 3.0, 0.0]
  uav4:
    vehicle: ardrone
    controller: mfc
    initial_position: [3.0, 3.0, 0.0]
    enabled: false
