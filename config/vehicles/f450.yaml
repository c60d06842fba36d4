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
