duration: 1
output_step: 0.1
initial:
  dtheta_r: 1
wheel_rates:
  - [0, 1, 1]
