# bench10: the benchmark scenario of the performance issue (RICIMAF parameters, data/params.yaml).
# From rest with the caster at sigma0 = 0.3; torques ramp up over 1 s, a turn from 3 s, a
# counter-turn with reverse torque on the right wheel from 6 s. 10 s, rows every 0.01 s.
duration: 10.0
output_step: 0.01
initial:
  sigma: 0.3
torque:
  - [0.0, 0.0, 0.0]
  - [1.0, 0.03, 0.03]
  - [3.0, 0.03, 0.03]
  - [3.001, 0.03, 0.0]
  - [6.0, 0.03, 0.0]
  - [6.001, -0.01, 0.02]
  - [10.0, -0.01, 0.02]
