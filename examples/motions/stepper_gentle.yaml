# stepper_gentle: a gentle step-rate command for `ricimaf-sim drive` (docs/stepper.md): both
# wheels ramp to 7.5 rad/s (0.3 m/s) over 0.8 s, a left turn (9 / 6 rad/s) from 2 to 3.5 s, then
# a stop by 5 s; the motors follow with load angles well below pi/2 and lose no step.
duration: 6.0
output_step: 0.01
initial:
  sigma: 0.2
wheel_rates:
  - [0.0, 0.0, 0.0]
  - [0.8, 7.5, 7.5]
  - [2.0, 7.5, 7.5]
  - [2.3, 9.0, 6.0]
  - [3.5, 9.0, 6.0]
  - [3.8, 7.5, 7.5]
  - [4.2, 7.5, 7.5]
  - [5.0, 0.0, 0.0]
