# A slalom through sampled points (slalom.csv: t, x, y; t only orders the rows): a natural cubic
# spline through them, driven once.
reference: {kind: samples, file: slalom.csv}
limits: {max_wheel_rate: 25.0, max_wheel_accel: 100.0, torque_reserve: 0.3, grip_reserve: 0.2}
