# Two laps clockwise round a circle of 0.25 m radius: the outer wheel's rate and the grip of the
# turn set the speed; the motors bind while it picks up speed.
reference: {kind: circle, centre: [0.0, 0.25], size: 0.25, rate: -1.0, start_phase: -1.5707963267948966}
limits: {max_wheel_rate: 30.0, max_wheel_accel: 150.0, torque_reserve: 0.3, grip_reserve: 0.2}
laps: 2
