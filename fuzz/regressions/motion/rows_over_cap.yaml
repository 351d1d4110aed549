duration: 1e300
output_step: 1e-300
wheel_rates:
  - [0, 1, 1]
