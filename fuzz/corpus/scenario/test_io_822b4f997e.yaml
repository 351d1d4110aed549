duration: 10.0
output_step: 0.01
initial:
  x: 1.0
  y: -2.0
  psi: 0.5
  theta_r: 3.0
  theta_l: 4.0
  sigma: 0.3
  theta_c: 7.0
  dtheta_r: 10.0
  dtheta_l: 9e0
torque:
  - [0.0, 0.02, 0.02]
  - [5.0, 0.02, -0.01]
