# Bitcraze Crazyflie 2.x, X frame.
# Mass, inertia, arm and drag: J. Förster, "System Identification of the Crazyflie 2.0
# Nano Quadrocopter", BSc thesis, ETH Zurich 2015 (m = 27 g; I = 1.395e-5, 1.436e-5,
# 2.173e-5 kg m^2; aerodynamic drag -9.1785e-7 / -10.311e-7 kg/rad x the sum of rotor
# speeds, evaluated here at hover: 4 x 1697 rad/s; torque/thrust ratio 0.005964 m).
# Thrust coefficient and rotor speed limit: RotorPy / UPenn MEAM 620 crazyflie_params
# (k_eta = 2.3e-8 N/(rad/s)^2, from 14.5 g of thrust at 2500 rad/s; limit 2500 rad/s).
# Motor time constant: RotorPy crazyflie_params tau_m = 0.072 s (the rotor speed's
# first-order response). Rotor inertia and rotational friction are not identified there: 0.
source: "Förster 2015 (ETH Zurich); RotorPy crazyflie_params"
m: 0.027
Ix: 1.395e-5
Iy: 1.436e-5
Iz: 2.173e-5
thrust_coeff: 2.3e-8
drag_coeff: 1.372e-10        # 0.005964 m x thrust_coeff
arm: 0.046
layout: x
spins: [1, -1, 1, -1]
Kft: [6.23e-3, 6.23e-3, 7.00e-3]
Kfa: [0.0, 0.0, 0.0]
rotor_inertia: 0.0
max_speed_factor: 1.473      # 2500 rad/s / 1697 rad/s hover
motor_time_constant: 0.072   # [s], RotorPy crazyflie_params tau_m
gains: robust-crazyflie       # config/gains/robust-crazyflie: tuned on this file
loses:     # the shipped cases (scenarios; step, step+<disturbance>) a law's default gains lose here, and why (test_registries)
  ibs:
    step+delay: "the 1 m step through a 2-sample odometry delay: over 0.5 m of error, on the 72 ms motor lag"
    payload100: "twice the flying mass; diverged"
  indi:
    payload100: "twice the flying mass; diverged"
    uncertainty: "diverged"
  mfc:
    step: "the 1 m step, undisturbed: over 0.3 m of error, on the 72 ms motor lag"
    basic: "no MFC gains within the bounds fly the Crazyflie's 72 ms motor lag (docs/guide.md, Tuning); diverged"
    combined: "no MFC gains within the bounds fly the Crazyflie's 72 ms motor lag (docs/guide.md, Tuning); diverged"
    gusty: "no MFC gains within the bounds fly the Crazyflie's 72 ms motor lag (docs/guide.md, Tuning); diverged"
    inertia_over: "no MFC gains within the bounds fly the Crazyflie's 72 ms motor lag (docs/guide.md, Tuning); diverged"
    light: "no MFC gains within the bounds fly the Crazyflie's 72 ms motor lag (docs/guide.md, Tuning); diverged"
    noise: "no MFC gains within the bounds fly the Crazyflie's 72 ms motor lag (docs/guide.md, Tuning); diverged"
    noise3: "no MFC gains within the bounds fly the Crazyflie's 72 ms motor lag (docs/guide.md, Tuning); diverged"
    noise5: "no MFC gains within the bounds fly the Crazyflie's 72 ms motor lag (docs/guide.md, Tuning); diverged"
    payload100: "no MFC gains within the bounds fly the Crazyflie's 72 ms motor lag (docs/guide.md, Tuning); diverged"
    uncertainty: "no MFC gains within the bounds fly the Crazyflie's 72 ms motor lag (docs/guide.md, Tuning); diverged"
    wind: "no MFC gains within the bounds fly the Crazyflie's 72 ms motor lag (docs/guide.md, Tuning); diverged"
    wind2: "no MFC gains within the bounds fly the Crazyflie's 72 ms motor lag (docs/guide.md, Tuning); diverged"
  pd:
    step+delay: "the 1 m step through a 2-sample odometry delay: over 0.5 m of error, on the 72 ms motor lag"
    gusty: "Dryden turbulence in a 3 m/s wind with noise and a 10 ms delay; diverged"
  rmfc:
    step+delay: "the 1 m step through a 2-sample odometry delay: over 0.5 m of error, on the 72 ms motor lag"
    step+turbulence: "the 1 m step through Dryden turbulence in a 2.2 m/s wind: over 0.5 m of error, on the 72 ms motor lag"
    gusty: "Dryden turbulence in a 3 m/s wind with noise and a 10 ms delay; diverged"
    inertia_over: "diverged"
    light: "diverged"
    noise5: "measurement noise Nc = 0.05 (eq. 37), beyond what these gains tolerate (docs/results.md, B); diverged"
    payload100: "twice the flying mass; diverged"
    wind2: "twice eq. 38's gust; diverged"
  se3:
    gusty: "Dryden turbulence in a 3 m/s wind with noise and a 10 ms delay; diverged"
