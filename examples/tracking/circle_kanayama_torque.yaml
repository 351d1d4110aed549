# A circle, Kanayama's loop, the computed-torque drive, encoder odometry (docs/tracking.md).
duration: 20.0
output_step: 0.01
initial: {x: 0.0, y: -0.05, psi: 0.1, sigma: 0.0}
reference:
  kind: circle
  centre: [0.0, 1.0]
  size: 1.0                   # radius [m]
  rate: 0.3                   # rad/s: 0.3 m/s along the circle
  start_phase: -1.5707963267948966   # start at (0, 0) heading +x
  reverse: false
controller:
  outer: kanayama
  gains: {kx: 10.0, ky: 64.0, ktheta: 16.0}   # docs/files.md's gains
  period: 0.001
  max_wheel_rate: 25.0
  max_wheel_accel: 100.0
  pose: odometry
  encoder_counts: 4096
  caster: tracked
drive:
  kind: torque
  kv: 50.0
