# stepper_lost_steps: a start too hard for the motors (docs/stepper.md): a turn commanded from rest
# in 60 ms (right 9, left 5 rad/s: 150 and 83 rad/s^2). The right motor needs more torque than its
# field gives, its load angle passes pi, it slips poles and stalls; the left keeps synchronism.
duration: 1.0
output_step: 0.005
initial:
  sigma: 0.1
wheel_rates:
  - [0.0, 0.0, 0.0]
  - [0.06, 9.0, 5.0]
