# Lee et al.'s SE(3) law on the AscTec Hummingbird as RotorPy 3.0.0 flies it
# (rotorpy/controllers/quadrotor_control.py SE3Control: kp_pos, kd_pos; kp_att, kd_att from
# rotorpy/vehicles/hummingbird_params.py), both at acceleration level as SE3Gains.
source: "RotorPy 3.0.0 SE3Control with hummingbird_params"
se3:
  k_x: [6.5, 6.5, 15.0]
  k_v: [4.0, 4.0, 9.0]
  k_R: [544.0, 544.0, 544.0]
  k_W: [46.64, 46.64, 46.64]
