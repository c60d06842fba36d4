# A vehicle: copy to config/vehicles/<name>.yaml (`--vehicle <name>`, or give the path).
# Every key is checked; the mixer follows from arm, layout and spins; the controller's
# nominal model is this vehicle's, with the scenario's model errors.
source: "where the numbers come from (a paper, a data sheet, a measurement)"
m: 0.5                   # mass [kg] (or `mass:`)
Ix: 0.003                # inertia [kg m^2], body x (FLU) (or `inertia: [Ix, Iy, Iz]`)
Iy: 0.003
Iz: 0.006
thrust_coeff: 8.0e-6     # rotor thrust = thrust_coeff * w^2 [N s^2]
drag_coeff: 2.4e-7       # rotor drag torque = drag_coeff * w^2 [N m s^2]
arm: 0.17                # centre to rotor [m]
layout: x                # plus | x
spins: [1, -1, 1, -1]    # rotor spin directions (+1 counter-clockwise seen from above)
motor_time_constant: 0.0 # [s] first-order rotor-speed lag (0: the rotors follow at once)
# gains: <dir>           # config/gains/<dir>/<law>.yaml tuned on this vehicle: what a flight
#                        # naming no gains file flies (`rmfc tune --vehicle <name> --out ...`)
# Kft: [0, 0, 0]         # translational friction [N s/m] (also the air-relative drag)
# Kfa: [0, 0, 0]         # rotational friction [N m s/rad]
# rotor_inertia: 0.0     # Jr [kg m^2] (the gyroscopic term; gyroscopic: false drops it)
# max_speed_factor: 2.0  # rotor speed limit / hover speed
# rotors: [[x, y, spin], ...]   # instead of arm/layout/spins: any 4-rotor geometry [m]
# substeps: 2            # RK4 steps per control period
# loses:                 # the shipped scenarios a law's default gains lose here, and why:
#   mfc: {noise5: "measurement noise Nc = 0.05; diverged"}   # test_registries holds it to the flights
