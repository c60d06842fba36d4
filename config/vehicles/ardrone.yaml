# Parrot AR.Drone: the paper's vehicle (Bouzid et al., CCTA 2017, Table 1 and its
# constants: m, I, b, d, l, Jr, friction), "+" frame as the paper's eq. (1)-(3).
source: "Bouzid, Siguerdidjane & Bestaoui, CCTA 2017, Table 1"
m: 0.429
Ix: 0.0022
Iy: 0.0029
Iz: 0.0048
thrust_coeff: 8.048e-6
drag_coeff: 2.423e-7
arm: 0.1785
layout: plus
spins: [1, -1, 1, -1]
Kft: [5.567e-4, 5.567e-4, 6.354e-4]
Kfa: [5.567e-4, 5.567e-4, 6.354e-4]
rotor_inertia: 2.03e-5
max_speed_factor: 2.0
motor_time_constant: 0.0     # the paper's model (eq. 1-3): the rotors follow at once
loses:     # the shipped cases (scenarios; step, step+<disturbance>) a law's default gains lose here, and why (test_registries)
  bs:
    noise5: "measurement noise Nc = 0.05 (eq. 37), beyond what these gains tolerate (docs/results.md, B); diverged"
  ibs:
    noise5: "measurement noise Nc = 0.05 (eq. 37), beyond what these gains tolerate (docs/results.md, B); diverged"
  mfc:
    noise3: "measurement noise Nc = 0.03 (eq. 37), beyond what these gains tolerate (docs/results.md, B); diverged"
    noise5: "measurement noise Nc = 0.05 (eq. 37), beyond what these gains tolerate (docs/results.md, B); diverged"
  rmfc:
    noise3: "measurement noise Nc = 0.03 (eq. 37), beyond what these gains tolerate (docs/results.md, B); diverged"
    noise5: "measurement noise Nc = 0.05 (eq. 37), beyond what these gains tolerate (docs/results.md, B); diverged"
  se3:
    noise5: "measurement noise Nc = 0.05 (eq. 37), beyond what these gains tolerate (docs/results.md, B); diverged"
