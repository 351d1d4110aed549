# docs/files.md's example tracking file (less its params line): its gains (kx 10, ky 64, ktheta 16)
# close the loop through the steppers' lightly damped resonance with too much gain, and the motors
# lose steps (docs/tracking.md: the loop gain there is about k_x / (2 zeta omega_n) = 2.7 > 1).
duration: 20.0
output_step: 0.01
initial: {x: 0.0, y: -0.05, psi: 0.1, sigma: 0.0}
reference:
  kind: lemniscate
  centre: [0.0, 0.0]
  size: 1.0                   # a [m]
  rate: 0.3                   # rad/s: up to 0.42 m/s
  reverse: false
controller:
  outer: kanayama
  gains: {kx: 10.0, ky: 64.0, ktheta: 16.0}
  period: 0.001
  max_wheel_rate: 25.0
  max_wheel_accel: 100.0
  pose: odometry
  encoder_counts: 4096
  caster: tracked
drive:
  kind: stepper
