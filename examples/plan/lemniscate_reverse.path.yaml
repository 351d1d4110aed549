# The same lap driven backwards (the robot faces away from the direction of travel; its caster
# leads and swings round to pi, where it trails again).
reference: {kind: lemniscate, centre: [0.0, 0.0], size: 1.0, rate: 0.3, reverse: true}
limits: {max_wheel_rate: 25.0, max_wheel_accel: 100.0, torque_reserve: 0.3, grip_reserve: 0.2}
