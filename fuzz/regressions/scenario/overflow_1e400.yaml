duration: 1
output_step: 0.1
initial: {x: 1e400}
torque:
  - [0, 1, 1]
