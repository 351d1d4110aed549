# stepper_fast_cruise: a cruise at 1.5 m/s (37.5 rad/s of the wheel), above the onset of the
# voltage limit (35.7 rad/s with data/params.yaml: 12 V, 1.2 A, 1.5 ohm, 2.8 mH), where the torque
# amplitude falls with speed (docs/stepper.md, the pull-out curve). A slow ramp over 4 s keeps the
# acceleration torque below the little pull-out torque left near the top; then a stop over 3 s.
duration: 10.0
output_step: 0.01
initial:
  sigma: 0.0
wheel_rates:
  - [0.0, 0.0, 0.0]
  - [4.0, 37.5, 37.5]
  - [7.0, 37.5, 37.5]
  - [10.0, 0.0, 0.0]
