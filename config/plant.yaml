# plant_node parameters, generated from its PARAMS by `make params` (rmfc_ros/stack/paramdocs.py):
# `plant_node --ros-args --params-file config/plant.yaml`. Keyed /** so that a
# namespaced node (-r __ns:=/uav1) takes them too. live: applied from the next sample;
# the others are fixed for the run.
/**:
  ros__parameters:
    scenario: basic                      # scenario name or YAML path
    vehicle: ardrone                     # vehicle name or YAML path (config/vehicles), or rotorpy:<name>
    plant: paper                         # the body that flies: paper (the paper's model) or rotorpy (RotorPy's Multirotor, on RotorPy's vehicles); paper | rotorpy
    trajectory: square                   # the flight's trajectory (its duration is the flight's unless `duration` is set)
    mode: lockstep                       # lockstep (every sample waits for its command: the wall clock decides nothing) or realtime (the plant steps on a 100 Hz wall timer); lockstep | realtime
    duration: 0.0                        # flight time [s]; 0 = the trajectory's (40 s for the square); [0.0, 3600.0]
    period: 0.01                         # control period [s]; [0.001, 0.1]
    step_timeout: 2.0                    # lockstep: wall seconds of waiting (for a command or the recorder) after which the plant warns, naming stopped peers, and again every as many; realtime: wall seconds sample 0 waits for the first command; [0.001, 60.0]; live
    command_timeout: 0.2                 # realtime: sim seconds a command stays valid after its stamp; [0.001, 10.0]; live
    failsafe_duration: 0.5               # sim seconds flown on the failsafe before the run ends; [0.0, 600.0]; live
    noise_seed: -1                       # noise seed; -1 = the scenario's; [-1, 2147483647]
    wait_for_subscribers: 1              # odom subscribers to wait for; [0, 100]
    wait_for_nodes: ''                   # comma-separated nodes (relative to this namespace) whose diagnostics must say their links are matched before the flight
    clock: publish                       # publish: this plant's /clock; follow: step on the fleet leader's (lockstep); publish | follow
    fleet: ''                            # leader of a fleet: comma-separated namespaces of the follower plants to keep in step (e.g. /uav2,/uav3)
    wait_for_recorder: false             # lockstep: pause for the recorder (recorder/progress), and start only once it is up
    start_timeout: 30.0                  # wall time to wait for them [s]; [0.1, 3600.0]
    abort_distance: 100.0                # distance from the origin that ends the run as diverged [m]; [1.0, 1000000.0]; live
    start_settle: 0.5                    # wait after every link is matched [s]; [0.0, 60.0]
    foreign_publishers: stop             # a publisher on a loop topic (odom, ground truth, /clock, cmd_wrench, reference, disturbance, recorder progress, diagnostics) that the flight did not start with: stop ends the run as an infrastructure failure naming it (realtime: after the failsafe), and the flight starts only with one publisher per loop topic; warn logs it once and leaves it to the gates; stop | warn
    timing_file: ''                      # JSON file to write the wall times of samples and command latencies to at exit; empty = none
    frame_prefix: ''                     # prefix of the frame ids (odom, base_link), e.g. uav1/ in a fleet; the same on every node of a vehicle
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
