duration: 1
torque:
  - [0, 1, 1]
