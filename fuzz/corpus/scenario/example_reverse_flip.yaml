# Braking into reverse: the robot rolls forward at 10 rad/s per wheel (0.4 m/s); a constant
# negative torque stops it and drives it backwards, and the trailing caster swings round through
# pi/2 to trail on the other side (the caster flip, near t = 0.8 s). The torque is released at
# 1.2 s, before the backward run turns unstable (see tests/reference/README.md, reverse_flip).
duration: 2.0
output_step: 0.005
initial:
  sigma: 0.1           # rad: a small initial offset decides which way the caster flips
  dtheta_r: 10.0       # rad/s
  dtheta_l: 10.0
torque:
  - [0.0, -0.04, -0.04]
  - [1.0, -0.04, -0.04]
  - [1.2, 0.0, 0.0]
