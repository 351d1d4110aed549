# Run with --params examples/tracking/weak_motors.params.yaml (the stepper drivers at 0.3 A): a slow
# circle started 5 cm behind the reference with no acceleration limit, so the first command is a
# step-rate jump the weak motors cannot follow: they lose steps, then fall back into step.
# The same with wheel encoders (docs/tracking.md).
duration: 10.0
output_step: 0.01
initial: {x: -0.05, y: -0.5, psi: 0.0, sigma: 0.0, dtheta_r: 0.75, dtheta_l: 0.5}
reference:
  kind: circle
  centre: [0.0, 0.0]
  size: 0.5
  rate: 0.05                  # 0.025 m/s: wheel rates 0.75 and 0.5 rad/s
  start_phase: -1.5707963267948966
controller:
  outer: kanayama
  gains: {kx: 3.0, ky: 16.0, ktheta: 8.0}
  period: 0.001
  pose: odometry              # wheel encoders: the controller sees the lost steps and makes them good
  encoder_counts: 4096
  caster: tracked
drive:
  kind: stepper
