# Parameters of the RICIMAF robot (docs/model.md section 3), SI units throughout.
#
# The paper gives two numbers: the driven wheel radius r = 4 cm and the track width l = 20 cm.
# Everything else below is our estimate for a small two-wheeled robot of that size; replace the
# estimates with measured values when you have them. Every geometry and inertia key is required;
# a motor or friction key left out takes its neutral value (rotor_inertia 0, gear_ratio 1,
# axle_viscous 0, swivel_viscous 0, ground_mu 0.8). The stepper section (docs/model.md section 13) may
# be left out as a whole (then only the torque-driven commands run); when it is there every key in
# it is required but run_current, which defaults to rated_current.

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
  # I_c is about the vertical through C, the chassis mass centre. The paper's I_c is about the axle
  # midpoint O, I_c(paper) = I_c + m_c a^2: take m_c a^2 off a value about O before it goes here
  # (docs/paper-mapping.md, erratum 14).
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

stepper:
  rotor_teeth: 50               # N_r [-], datasheet: a 1.8 degree hybrid stepper (200 full steps per turn); an integer
  holding_torque: 0.40          # T_hold [N m], datasheet (17HS4401 class): both phases at the rated current
  rated_current: 1.7            # I_rated [A RMS], datasheet: rated phase current
  phase_resistance: 1.5         # R [ohm], datasheet: per phase
  phase_inductance: 2.8e-3      # L [H], datasheet: per phase
  detent_torque: 0.015          # T_d [N m], estimate: detent amplitude (the datasheet gives at most 0.022)
  damping: 5.0e-3               # b_m [N m s/rad], estimate: eddy currents and the driver, at the shaft
  run_current: 1.2              # I_run [A RMS], estimate: the driver's current setting (70 % of rated)
  supply_voltage: 12.0          # V_s [V], estimate: the driver's supply (a 12 V battery)
