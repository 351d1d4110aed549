# The circle of circle_*.yaml driven backwards (reference.reverse: psi_d + pi, v_d < 0): Kanayama's loop tracks it.
# The robot starts facing -x, its caster already trailing for reverse motion (sigma = pi).
duration: 20.0
output_step: 0.01
initial: {x: 0.0, y: -0.05, psi: 3.2415926535897931, sigma: 3.141592653589793}
reference:
  kind: circle
  centre: [0.0, 1.0]
  size: 1.0
  rate: 0.3
  start_phase: -1.5707963267948966
  reverse: true
controller:
  outer: kanayama
  gains: {kx: 10.0, ky: 64.0, ktheta: 16.0}   # with |v_d| in the heading term: stable reversing
  period: 0.001
  max_wheel_rate: 25.0
  max_wheel_accel: 100.0
  pose: odometry
  encoder_counts: 4096
  caster: tracked
drive:
  kind: torque
  kv: 50.0
