duration: 1
duration: 2
output_step: 0.1
torque:
  - [0, 1, 1]
