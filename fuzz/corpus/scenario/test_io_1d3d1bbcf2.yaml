initial: {sigma: 1.7976931348623159e308}
duration: 1
output_step: 0.1
torque:
  - [0, 1, 1]
