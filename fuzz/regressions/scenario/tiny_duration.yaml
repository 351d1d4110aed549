duration: 1e-10
output_step: 1
torque:
  - [0, 1, 1]
