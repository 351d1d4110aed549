# lemniscate_kanayama_torque.yaml with a controller whose model has the chassis 30 % too heavy
# (controller_mass30.params.yaml; the robot is the --params file): the robustness question.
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
  gains: {kx: 10.0, ky: 64.0, ktheta: 16.0}   # docs/files.md's gains
  period: 0.001
  max_wheel_rate: 25.0
  max_wheel_accel: 100.0
  pose: odometry
  encoder_counts: 4096
  caster: tracked
  params: controller_mass30.params.yaml   # the controller's own (wrong) model
drive:
  kind: torque
  kv: 50.0
