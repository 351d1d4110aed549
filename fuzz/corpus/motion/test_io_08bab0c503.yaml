duration: 6.0
output_step: 0.01
initial:
  sigma: 0.3
wheel_rates:
  - [0.0, 0.0, 0.0]
  - [1.0, 10.0, 10.0]
