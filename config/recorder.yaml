# recorder_node parameters, generated from its PARAMS by `make params` (rmfc_ros/stack/paramdocs.py):
# `recorder_node --ros-args --params-file config/recorder.yaml`. Keyed /** so that a
# namespaced node (-r __ns:=/uav1) takes them too. live: applied from the next sample;
# the others are fixed for the run.
/**:
  ros__parameters:
    bag: ''                 # output rosbag2 directory (must not exist or be empty)
    period: 0.01            # sample period [s], to find gaps in stamps; [0.001, 0.1]
    stop_with_plant: false  # end (close the bag, exit) once the plant's outcome is in diagnostics and its samples are recorded
