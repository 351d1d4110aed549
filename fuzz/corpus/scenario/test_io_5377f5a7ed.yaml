duration: 1
output_step: 0.1
initial:
  sigma: abc
torque:
  - [0, 1, 1]
