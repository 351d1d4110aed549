duration: 1
output_step: 0.1
initial:
  dtheta_l: 1
wheel_rates:
  - [0, 1, 1]
