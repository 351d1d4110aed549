# A left turn: the robot gets going straight, then the right wheel pushes harder than the left.
duration: 5.0
output_step: 0.01
initial:
  sigma: 0.0
torque:                # [t (s), tau_r (N m), tau_l (N m)]
  - [0.0, 0.0, 0.0]
  - [0.5, 0.015, 0.015]
  - [1.5, 0.015, 0.015]
  - [1.7, 0.02, -0.005]  # differential torque: yaw to the left
  - [3.5, 0.02, -0.005]
  - [3.7, 0.0, 0.0]      # release
