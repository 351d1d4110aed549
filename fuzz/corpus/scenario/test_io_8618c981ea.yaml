duration: 1e3
output_step: 1e-9
torque:
  - [0, 1, 1]
