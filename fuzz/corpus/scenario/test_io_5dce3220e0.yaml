duration: 1
output_step: 0.1
torque:
  - [1, 1, 1]
  - [0.5, 2, 2]
