# trajectory_node parameters, generated from its PARAMS by `make params` (rmfc_ros/stack/paramdocs.py):
# `trajectory_node --ros-args --params-file config/trajectory.yaml`. Keyed /** so that a
# namespaced node (-r __ns:=/uav1) takes them too. live: applied from the next sample;
# the others are fixed for the run.
/**:
  ros__parameters:
    trajectory: square                   # trajectory kind, preset, or YAML/CSV file
    period: 0.01                         # the flight's control period [s]: a /clock tick further past the last one is refused; [0.001, 0.1]
    frame_prefix: ''                     # prefix of the frame ids (odom, base_link), e.g. uav1/ in a fleet; the same on every node of a vehicle
    stop_with_plant: false               # exit once this vehicle's plant_node has put the run's outcome on diagnostics (the launch files set it)
    limits.max_position: 1000.0          # gate bound: |p| from the odom origin [m]; [1.0e-06, 1000000000000.0]; live
    limits.max_speed: 30.0               # gate bound: |v| [m/s]; [1.0e-06, 1000000000000.0]; live
    limits.max_tilt: 1.3962634015954636  # gate bound: |roll|, |pitch| [rad]; [1.0e-06, 1000000000000.0]; live
    limits.max_rate: 20.0                # gate bound: each Euler rate [rad/s]; [1.0e-06, 1000000000000.0]; live
    limits.jump: 0.25                    # gate bound: position innovation at dt = 0 [m]; [1.0e-06, 1000000000000.0]; live
    limits.max_acceleration: 50.0        # gate bound: widens the jump gate with dt [m/s^2]; [1.0e-06, 1000000000000.0]; live
    limits.max_thrust: 60.0              # gate bound: u1 [N]; [1.0e-06, 1000000000000.0]; live
    limits.max_torque: 5.0               # gate bound: |u2|, |u3|, |u4| [N m]; [1.0e-06, 1000000000000.0]; live
    limits.max_disturbance: 500.0        # gate bound: each generalized acceleration of dF^ [m/s^2, rad/s^2]; [1.0e-06, 1000000000000.0]; live
    limits.quaternion_norm: 0.01         # gate bound: how far an orientation quaternion's norm may be from 1 [-]; [1.0e-06, 1000000000000.0]; live
    realtime_priority: 0                 # SCHED_FIFO priority of every thread of the node's process (0 = normal scheduling); refused by the OS: one line, and the node runs at normal priority; [0, 98]
    lock_memory: true                    # with realtime_priority: lock the process's memory (mlockall), so that no page fault stalls a period
    cpus: ''                             # CPU affinity of the node's process: comma-separated CPU numbers (e.g. 1 or 0,1); empty = any
