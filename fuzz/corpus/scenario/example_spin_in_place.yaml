# Spin in place: opposite torques start the robot turning about the axle midpoint O, and the
# caster, pushed sideways, swivels towards its circle round O (sigma reaches 1.26 rad at 0.8 s).
# Under torque control the spin does not stay in place: the chassis mass centre sits ahead of the
# axle (com_offset), and its centrifugal pull drives the robot forward, so after the release the
# spin opens into a forward arc (v is about 0.28 m/s at 3 s). To hold a pure spin, command the
# wheel rates instead (an `inverse` motion with dtheta_r = -dtheta_l).
duration: 3.0
output_step: 0.01
initial:
  sigma: 0.05
torque:
  - [0.0, 0.0, 0.0]
  - [0.3, 0.01, -0.01]
  - [1.0, 0.01, -0.01]
  - [1.3, 0.0, 0.0]    # release (no friction by default, so the motion goes on)
