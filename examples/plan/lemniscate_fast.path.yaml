# The lemniscate lap with loose kinematic limits: the motors' speed-dependent torque (the pull-out
# curve under the 12 V supply, docs/model.md section 13) and the grip of the turns set the speed.
reference: {kind: lemniscate, centre: [0.0, 0.0], size: 1.0, rate: 0.3}
limits: {max_wheel_rate: 80.0, max_wheel_accel: 400.0, torque_reserve: 0.3, grip_reserve: 0.2}
