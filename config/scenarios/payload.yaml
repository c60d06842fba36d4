# Extra payload: a camera of 50 % of the vehicle's mass at the centre of mass
# (flying mass x 1.5, inertia unchanged); the controller still assumes 0.429 kg.
name: payload
description: flying mass x 1.5 (point mass at the CoM)
payload_mass_factor: 1.5
