duration: 100000
output_step: 1e-3
torque: [[0, 1, 1]]
