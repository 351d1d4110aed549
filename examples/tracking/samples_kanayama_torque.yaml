# A reference from samples (s_curve.csv: t, x, y, psi, v, omega every 0.1 s of the path
# p(t) = (0.25 t, 0.4 sin 0.4 t), linear in between), Kanayama's loop, the computed-torque drive.
duration: 20.0
output_step: 0.01
initial: {x: 0.0, y: -0.05, psi: 0.5, sigma: 0.0}
reference:
  kind: samples
  file: s_curve.csv           # relative to this file's directory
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
  kind: torque
  kv: 50.0
