initial: {x: 1e-400, y: -1e-400, psi: 2.5e-324}
duration: 1
output_step: 0.1
torque:
  - [0, 1, 1]
