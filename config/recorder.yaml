# recorder_node parameters, generated from its PARAMS by `make params` (rmfc_ros/stack/paramdocs.py):
# `recorder_node --ros-args --params-file config/recorder.yaml`. Keyed /** so that a
# namespaced node (-r __ns:=/uav1) takes them too. live: applied from the next sample;
# the others are fixed for the run.
/**:
  ros__parameters:
    bag: ''                 # output rosbag2 directory (must not exist or be empty)
    period: 0.01            # sample period [s], to find gaps in stamps; [0.001, 0.1]
    stop_with_plant: false  # end (close the bag, exit) once the plant's outcome is in diagnostics and its samples are recorded
    realtime_priority: 0    # SCHED_FIFO priority of every thread of the node's process (0 = normal scheduling); refused by the OS: one line, and the node runs at normal priority; [0, 98]
    lock_memory: true       # with realtime_priority: lock the process's memory (mlockall), so that no page fault stalls a period
    cpus: ''                # CPU affinity of the node's process: comma-separated CPU numbers (e.g. 1 or 0,1); empty = any
