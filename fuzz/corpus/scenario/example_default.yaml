# The default simulation of the README: a few seconds of a run and a turn with the RICIMAF
# parameters (data/params.yaml).
#   ricimaf-sim simulate --params data/params.yaml --scenario examples/scenarios/default.yaml
duration: 5.0          # s
output_step: 0.01      # s
initial:
  sigma: 0.3           # rad: the caster starts turned and aligns during the run
torque:                # [t (s), tau_r (N m), tau_l (N m)], linear in between
  - [0.0, 0.0, 0.0]
  - [1.0, 0.02, 0.02]  # ramp up
  - [2.5, 0.02, 0.02]  # straight run
  - [2.6, 0.02, 0.0]   # left turn: only the right wheel drives
  - [5.0, 0.02, 0.0]
