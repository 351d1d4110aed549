duration: 20.0
output_step: 0.01
initial: {x: 0.0, y: -0.05, psi: 0.1, sigma: 0.0}   # the robot's start, off the reference
reference:
  kind: lemniscate            # circle | lemniscate | samples
  centre: [0.0, 0.0]
  size: 1.0                   # circle: radius; lemniscate: a
  rate: 0.3                   # rad/s, signed
  # start_phase: 0.0          # circle only
  # file: plan.csv            # samples only: columns t,x,y,psi,v,omega
  reversed: false
controller:
  outer: kanayama             # kanayama | lookahead
  gains: {kx: 10.0, ky: 64.0, ktheta: 16.0}   # lookahead: {distance: 0.05, k: 5.0}
  period: 0.001               # s
  max_wheel_rate: 25.0        # rad/s
  max_wheel_accel: 100.0      # rad/s^2
  pose: odometry              # odometry (wheel encoders) | steps (commanded step counts, stepper drive only) | true
  encoder_counts: 4096        # per motor revolution; 0 = exact angles
  caster: tracked             # tracked | true
  params: data/params.yaml    # the controller's model (default: the robot's --params)
drive:
  kind: torque
  kv: 50.0                    # torque drive: inner-loop gain [1/s]
