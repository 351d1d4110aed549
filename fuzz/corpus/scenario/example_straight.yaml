# Straight run: equal torques on both wheels accelerate the robot along x; it then coasts.
# The caster starts slightly turned (sigma = 0.2 rad) and aligns behind its swivel axis.
duration: 4.0          # s
output_step: 0.01      # s
initial:
  sigma: 0.2           # rad
torque:                # [t (s), tau_r (N m), tau_l (N m)]
  - [0.0, 0.0, 0.0]
  - [0.5, 0.02, 0.02]  # ramp up over 0.5 s
  - [2.0, 0.02, 0.02]  # hold
  - [2.2, 0.0, 0.0]    # release: coast (no friction by default, so the speed stays)
