# Parameters of the RICIMAF robot (docs/model.md section 3), SI units throughout.
#
# The paper gives two numbers: the driven wheel radius r = 4 cm and the track width l = 20 cm.
# Everything else below is our estimate for a small two-wheeled robot of that size; replace the
# estimates with measured values when you have them. Every geometry and inertia key is required;
# a motor or friction key left out takes its neutral value (rotor_inertia 0, gear_ratio 1,
# axle_viscous 0, swivel_viscous 0, ground_mu 0.8).

geometry:
  wheel_radius: 0.04            # r [m], from the paper
  track_width: 0.20             # l [m], from the paper: between the driven wheel centres
  com_offset: 0.02              # a [m], estimate: chassis mass centre this far ahead of the axle midpoint
  caster_pivot_offset: 0.10     # a+b [m], estimate: caster swivel axis ahead of the axle (< 0 = caster at the rear)
  caster_trail: 0.02            # d [m], estimate: swivel axis to caster wheel centre, horizontally
  caster_wheel_radius: 0.0125   # r_c [m], estimate
  com_height: 0.05              # h_G [m], estimate: height of the whole robot's mass centre (used for the loads only)

inertia:
  chassis_mass: 1.5             # m_c [kg], estimate: frame, motors, electronics and battery
  chassis_yaw_inertia: 0.012    # I_c [kg m^2], estimate: about the vertical through the chassis mass centre
  wheel_mass: 0.06              # m_w [kg], estimate, for each driven wheel
  wheel_spin_inertia: 4.8e-5    # J_w [kg m^2], estimate: a uniform disc, m_w r^2 / 2
  wheel_yaw_inertia: 2.5e-5     # I_wd [kg m^2], estimate: a driven wheel about a vertical diameter
  fork_mass: 0.01               # m_f [kg], estimate: caster fork, mass centre on the swivel axis
  fork_yaw_inertia: 1.0e-6      # I_f [kg m^2], estimate: fork about the swivel axis
  caster_wheel_mass: 0.015      # m_cw [kg], estimate
  caster_wheel_spin_inertia: 1.17e-6  # J_c [kg m^2], estimate: caster wheel about its axle
  caster_wheel_yaw_inertia: 5.9e-7    # I_cd [kg m^2], estimate: caster wheel about a vertical diameter

motor:
  rotor_inertia: 5.4e-6         # J_m [kg m^2], estimate: rotor of a NEMA-17 size stepper
  gear_ratio: 1.0               # N [-], estimate: wheels mounted directly on the motor shafts

friction:
  axle_viscous: 0.0             # c_w [N m s/rad]: the paper neglects friction
  swivel_viscous: 0.0           # c_s [N m s/rad]: the paper neglects friction
  ground_mu: 0.8                # mu [-], estimate: rubber on a hard floor (only for the slip report)
