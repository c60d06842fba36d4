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
  indi:
    noise5: "the default file, config/gains/indi.yaml, is untuned (Table 2's K_ES, K_DI): --gains config/gains/robust/indi.yaml flies it; measurement noise Nc = 0.05 (eq. 37), beyond what these gains tolerate (docs/results.md, B); diverged"
  mfc:
    gusty: "the default file, config/gains/mfc.yaml, is tuned on basic alone: --gains config/gains/robust/mfc.yaml flies it; Dryden turbulence in a 3 m/s wind with noise and a 10 ms delay; diverged"
    noise: "the default file, config/gains/mfc.yaml, is tuned on basic alone: --gains config/gains/robust/mfc.yaml flies it; diverged"
    noise3: "measurement noise Nc = 0.03 (eq. 37), beyond what these gains tolerate (docs/results.md, B); diverged"
    noise5: "measurement noise Nc = 0.05 (eq. 37), beyond what these gains tolerate (docs/results.md, B); diverged"
  pd:
    payload100: "the default file, config/gains/pd.yaml, is hand-set: --gains config/gains/robust/pd.yaml flies it; twice the flying mass; ISE 60 m^2 s over 40 s: RMS error over 1 m"
  rmfc:
    gusty: "the default file, config/gains/rmfc.yaml, is tuned on basic alone: --gains config/gains/robust/rmfc.yaml flies it; Dryden turbulence in a 3 m/s wind with noise and a 10 ms delay; diverged"
    noise3: "measurement noise Nc = 0.03 (eq. 37), beyond what these gains tolerate (docs/results.md, B); diverged"
    noise5: "measurement noise Nc = 0.05 (eq. 37), beyond what these gains tolerate (docs/results.md, B); diverged"
  se3:
    noise5: "measurement noise Nc = 0.05 (eq. 37), beyond what these gains tolerate (docs/results.md, B); diverged"
    uncertainty: "the default file, config/gains/se3.yaml, is untuned (Table 2's K_ES, K_DI): --gains config/gains/robust/se3.yaml flies it; diverged"
