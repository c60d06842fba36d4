# Beyond the paper, a case no gains were tuned on: the vehicle flies 20 % lighter than the
# controller's model (a battery swapped for a smaller one); the controller assumes its file's mass.
name: light
description: flying mass x 0.8
payload_mass_factor: 0.8
