output_step: 0.1
torque:
  - [0, 1, 1]
