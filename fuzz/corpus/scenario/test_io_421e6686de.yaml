duration: 99999.999
output_step: 1e-3
torque: [[0, 1, 1]]
