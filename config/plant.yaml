# plant_node parameters: `plant_node --ros-args --params-file config/plant.yaml`. Keyed
# /** so that a namespaced plant (-r __ns:=/uav1) still takes them; every value here is
# the node's declared default (test_params_files_hold_the_declared_defaults).
/**:
  ros__parameters:
    scenario: basic            # config/scenarios/<name>.yaml or a path
    vehicle: ardrone           # config/vehicles/<name>.yaml or a path
    trajectory: square         # its duration is the flight's unless `duration` is set
    mode: lockstep             # lockstep | realtime
    duration: 0.0              # [s]; 0 = the trajectory's
    period: 0.01               # [s], 100 Hz
    step_timeout: 2.0          # lockstep: wall seconds to wait for a sample's command; then failsafe
    command_timeout: 0.2       # realtime: sim seconds a command stays valid after its stamp; then failsafe
    failsafe_duration: 0.5     # [s] flown on the failsafe (level, brake, descend) before the run ends failed
    wait_for_recorder: false   # lockstep: pause for the recorder (rmfc run sets it)
    noise_seed: -1             # -1 = the scenario's seed
    wait_for_subscribers: 1    # odom subscribers before sample 0 (rmfc run sets 2 or 3)
    wait_for_nodes: ""         # comma-separated nodes whose diagnostics must say "links matched" first
    start_timeout: 30.0        # [s] give up if they never appear
    start_settle: 0.5          # [s] after they appear (both modes wait for them)
    abort_distance: 100.0      # [m] a run that leaves this ball has diverged
    timing_file: ""            # JSON of sample wall times and odom->cmd latencies, written at exit
