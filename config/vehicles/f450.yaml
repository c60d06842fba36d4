# A 450-size X quadrotor (DJI F450 class, ~1.5 kg with battery).
# Mass, inertia, thrust and torque coefficients: FlyEval (Quan Quan's group, Beihang
# University, flyeval.com), model "Quadcopter-450mm-1.5kg-7min-DJI": m = 1.5 kg,
# I = diag(1.745e-2, 1.745e-2, 3.175e-2) kg m^2, Ct = 1.105e-5 N/(rad/s)^2,
# Cm = 1.489e-7 N m/(rad/s)^2. Arm: half the frame's 450 mm motor-to-motor diagonal.
# Estimates, not identified (order of magnitude only): the rotor inertia of a 10 inch
# propeller with its motor bell, the friction coefficients, and the rotor speed limit
# (thrust/weight 2.25). Motor time constant: PX4 SITL's SIH quadrotor default SIH_T_TAU =
# 0.05 s (a 1 kg X frame; RotorPy px4_sihsim_quadx_params tau_m), not identified for the F450.
source: "FlyEval Quadcopter-450mm-1.5kg-7min-DJI; estimates where marked"
m: 1.5
Ix: 1.745e-2
Iy: 1.745e-2
Iz: 3.175e-2
thrust_coeff: 1.105e-5
drag_coeff: 1.489e-7
arm: 0.225
layout: x
spins: [1, -1, 1, -1]
Kft: [0.1, 0.1, 0.15]        # estimate
Kfa: [1.0e-3, 1.0e-3, 1.5e-3]  # estimate
rotor_inertia: 6.0e-5        # estimate
max_speed_factor: 1.5        # estimate
motor_time_constant: 0.05    # [s], PX4 SIH_T_TAU default (estimate for this class)
gains: robust-f450            # config/gains/robust-f450: tuned on this file
loses:     # the shipped cases (scenarios; step, step+<disturbance>) a law's default gains lose here, and why (test_registries)
  bs:
    step+delay: "the 1 m step through a 2-sample odometry delay: over 0.5 m of error, on the 50 ms motor lag"
    inertia_over: "diverged"
  ibs:
    step+delay: "the 1 m step through a 2-sample odometry delay: over 0.5 m of error, on the 50 ms motor lag"
  indi:
    step: "the 1 m step, undisturbed: over 0.3 m of error, on the 50 ms motor lag"
    payload100: "twice the flying mass; diverged"
    wind2: "twice eq. 38's gust; diverged"
  mfc:
    step: "the 1 m step, undisturbed: over 0.3 m of error, on the 50 ms motor lag"
    combined: "MFC on the F450's 50 ms motor lag: its robust gains lose 4 of the 7 tuning flights (docs/guide.md, Tuning); diverged"
    gusty: "MFC on the F450's 50 ms motor lag: its robust gains lose 4 of the 7 tuning flights (docs/guide.md, Tuning); diverged"
    light: "MFC on the F450's 50 ms motor lag: its robust gains lose 4 of the 7 tuning flights (docs/guide.md, Tuning); diverged"
    noise: "MFC on the F450's 50 ms motor lag: its robust gains lose 4 of the 7 tuning flights (docs/guide.md, Tuning); diverged"
    noise3: "MFC on the F450's 50 ms motor lag: its robust gains lose 4 of the 7 tuning flights (docs/guide.md, Tuning); diverged"
    noise5: "MFC on the F450's 50 ms motor lag: its robust gains lose 4 of the 7 tuning flights (docs/guide.md, Tuning); diverged"
    payload100: "MFC on the F450's 50 ms motor lag: its robust gains lose 4 of the 7 tuning flights (docs/guide.md, Tuning); diverged"
    wind: "MFC on the F450's 50 ms motor lag: its robust gains lose 4 of the 7 tuning flights (docs/guide.md, Tuning); diverged"
    wind2: "MFC on the F450's 50 ms motor lag: its robust gains lose 4 of the 7 tuning flights (docs/guide.md, Tuning); diverged"
  pd:
    step+delay: "the 1 m step through a 2-sample odometry delay: over 0.5 m of error, on the 50 ms motor lag"
    gusty: "Dryden turbulence in a 3 m/s wind with noise and a 10 ms delay; diverged"
  rmfc:
    step: "the 1 m step, undisturbed: over 0.3 m of error, on the 50 ms motor lag"
    combined: "diverged"
    gusty: "Dryden turbulence in a 3 m/s wind with noise and a 10 ms delay; diverged"
    inertia_over: "diverged"
    noise: "diverged"
    noise3: "measurement noise Nc = 0.03 (eq. 37), beyond what these gains tolerate (docs/results.md, B); diverged"
    noise5: "measurement noise Nc = 0.05 (eq. 37), beyond what these gains tolerate (docs/results.md, B); diverged"
    payload100: "twice the flying mass; diverged"
    wind2: "twice eq. 38's gust; diverged"
  se3:
    step+delay: "the 1 m step through a 2-sample odometry delay: over 0.5 m of error, on the 50 ms motor lag"
