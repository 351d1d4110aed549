# drive_turn: the stepper-drive benchmark of the stepper issue (docs/performance.md): a 10 s run
# at 0.4 m/s with a turn, as a step-rate command for `ricimaf-sim drive` (data/params.yaml has the
# stepper: section). Both wheels ramp to 10 rad/s (0.4 m/s) in 1 s, cruise; the right wheel goes
# to 12 and the left to 8 rad/s over 0.5 s (omega = 0.8 rad/s, a left turn) from 3 s, back to
# 10/10 from 6 s, and the robot stops from 9 s. Rows every 0.01 s.
duration: 10.0
output_step: 0.01
initial:
  sigma: 0.3
wheel_rates:
  - [0.0, 0.0, 0.0]
  - [1.0, 10.0, 10.0]
  - [3.0, 10.0, 10.0]
  - [3.5, 12.0, 8.0]
  - [6.0, 12.0, 8.0]
  - [6.5, 10.0, 10.0]
  - [9.0, 10.0, 10.0]
  - [9.8, 0.0, 0.0]
