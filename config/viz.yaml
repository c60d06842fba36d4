# viz_node parameters, generated from its PARAMS by `make params` (rmfc_ros/stack/paramdocs.py):
# `viz_node --ros-args --params-file config/viz.yaml`. Keyed /** so that a
# namespaced node (-r __ns:=/uav1) takes them too. live: applied from the next sample;
# the others are fixed for the run.
/**:
  ros__parameters:
    arm: 0.18               # drawn arm length of the vehicle [m]; [0.01, 10.0]; live
    world_frame: ''         # a frame shared by a fleet: published on /tf_static as the parent of this vehicle's odom frame at origin.*; empty = none
    origin.x: 0.0           # x of the odom frame's origin in world_frame [m]; [-1000000.0, 1000000.0]
    origin.y: 0.0           # y of the odom frame's origin in world_frame [m]; [-1000000.0, 1000000.0]
    origin.z: 0.0           # z of the odom frame's origin in world_frame [m]; [-1000000.0, 1000000.0]
    frame_prefix: ''        # prefix of the frame ids (odom, base_link), e.g. uav1/ in a fleet; the same on every node of a vehicle
    stop_with_plant: false  # exit once this vehicle's plant_node has put the run's outcome on diagnostics (the launch files set it)
    realtime_priority: 0    # SCHED_FIFO priority of every thread of the node's process (0 = normal scheduling); refused by the OS: one line, and the node runs at normal priority; [0, 98]
    lock_memory: true       # with realtime_priority: lock the process's memory (mlockall), so that no page fault stalls a period
    cpus: ''                # CPU affinity of the node's process: comma-separated CPU numbers (e.g. 1 or 0,1); empty = any
