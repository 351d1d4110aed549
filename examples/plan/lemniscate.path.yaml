# ricimaf-sim plan --params data/params.yaml --path examples/plan/lemniscate.path.yaml
# The fastest lap of the tracking examples' lemniscate (size 1 m) from rest to rest, within
# docs/files.md's limits; the rate is ignored but for its sign (the direction round).
reference: {kind: lemniscate, centre: [0.0, 0.0], size: 1.0, rate: 0.3}
limits: {max_wheel_rate: 25.0, max_wheel_accel: 100.0, torque_reserve: 0.3, grip_reserve: 0.2}
laps: 1
