# Extra payload of 100 %: Table 3's MFC/R-MFC ISCI rows (2924, 2881) match mass x 2
# ((m g)^2 40 s x 4 = 2834 plus manoeuvres), its BS row matches x 1.5 (READING.md).
name: payload100
description: flying mass x 2 (what Table 3's MFC/R-MFC ISCI imply)
payload_mass_factor: 2.0
