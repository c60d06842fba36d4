# estimator_node parameters, generated from its PARAMS by `make params` (rmfc_ros/stack/paramdocs.py):
# `estimator_node --ros-args --params-file config/estimator.yaml`. Keyed /** so that a
# namespaced node (-r __ns:=/uav1) takes them too. live: applied from the next sample;
# the others are fixed for the run.
/**:
  ros__parameters:
    controller: rmfc                     # control law; any of `rmfc list`'s controllers
    estimator_mode: default              # estimator mode; default = the controller's
    window_position: 31                  # differentiator window, position rows (odd); [5, 401]
    window_attitude: 11                  # differentiator window, attitude rows (odd); [5, 401]
    feedforward: true                    # add chi_r'' to the position law
    command_filter_wn: 60.0              # reference-angle filter [rad/s], 0 = differences; [0.0, 1000.0]
    max_tilt: 1.0471975511965976         # tilt limit of eq. 5 [rad]; [0.01, 1.5]
    period: 0.01                         # control period [s]; [0.001, 0.1]
    gains_file: ''                       # gains YAML; empty = the vehicle's (its gains: directory), else config/gains/<controller>.yaml
    scenario: basic                      # scenario whose model error the controller has
    vehicle: ardrone                     # vehicle name or YAML whose nominal model the controller has
    autostart: true                      # configure and activate at start; false: wait for `ros2 lifecycle set` or a launch file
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
