# R-MFC on the Parrot AR.Drone as published: Bouzid, Siguerdidjane & Bestaoui, CCTA 2017,
# Table 2 (K_ES, K_DI at acceleration level, docs/paper/READING.md "Gains").
source: "Bouzid et al., CCTA 2017, Table 2"
rmfc:
  K_ES: [23.33, 22.19, 21.77, 18.77, 20.672, 19.16]
  K_DI: [5.05, 4.86, 4.99, 4.51, 5.00, 4.58]
