initial: {sigma: 0.0001e99999999999999999999}
duration: 1
output_step: 0.1
torque:
  - [0, 1, 1]
