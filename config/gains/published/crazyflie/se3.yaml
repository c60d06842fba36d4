# Lee et al.'s SE(3) law on the Crazyflie as RotorPy 3.0.0 flies it
# (rotorpy/controllers/quadrotor_control.py SE3Control: kp_pos, kd_pos; kp_att, kd_att from
# rotorpy/vehicles/crazyflie_params.py), both at acceleration level as SE3Gains.
source: "RotorPy 3.0.0 SE3Control with crazyflie_params"
se3:
  k_x: [6.5, 6.5, 15.0]
  k_v: [4.0, 4.0, 9.0]
  k_R: [310.0, 310.0, 310.0]
  k_W: [57.0, 57.0, 57.0]
