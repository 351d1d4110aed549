# Commanded wheel rates (stepper motors are commanded by speed): trapezoidal profiles with a left
# turn. `ricimaf-sim inverse` reports the torques this motion needs and whether the wheels grip.
duration: 4.0          # s
output_step: 0.01      # s
initial:
  sigma: 0.3           # rad (no dtheta_r / dtheta_l here: the profile gives the wheel rates)
wheel_rates:           # [t (s), dtheta_r (rad/s), dtheta_l (rad/s)], linear in between
  - [0.0, 0.0, 0.0]
  - [0.5, 10.0, 10.0]  # accelerate to 0.4 m/s
  - [1.5, 10.0, 10.0]  # cruise
  - [1.8, 12.0, 8.0]   # into a left turn (omega = 0.8 rad/s)
  - [3.0, 12.0, 8.0]
  - [3.6, 0.0, 0.0]    # stop, then rest
