# A second robot for the tests (any test may use it): a 4:1 gearbox between each motor and its
# wheel and the caster at the rear, so that a check can tell N^2 J_m from N J_m (the default file
# has N = 1) and catches a sign that only shows with p < 0 and a < 0. Friction is on, so the
# damping terms D are not zero. Invented values for a robot somewhat smaller than RICIMAF, SI
# units (docs/model.md section 3); every wheel is a rigid disc: 2 I_d >= J about its diameters.

geometry:
  wheel_radius: 0.03            # r [m]
  track_width: 0.16             # l [m]
  com_offset: -0.015            # a [m]: the chassis's mass centre behind the axle
  caster_pivot_offset: -0.09    # a+b [m]: a rear caster
  caster_trail: 0.025           # d [m]
  caster_wheel_radius: 0.015    # r_c [m]
  com_height: 0.045             # h_G [m]

inertia:
  chassis_mass: 1.2             # m_c [kg]
  chassis_yaw_inertia: 0.008    # I_c [kg m^2]
  wheel_mass: 0.05              # m_w [kg]
  wheel_spin_inertia: 2.25e-5   # J_w [kg m^2]: a uniform disc, m_w r^2 / 2
  wheel_yaw_inertia: 1.29e-5    # I_wd [kg m^2]: m_w (r^2 / 4 + w^2 / 12), width w = 2 cm
  fork_mass: 0.012              # m_f [kg]
  fork_yaw_inertia: 1.5e-6      # I_f [kg m^2]
  caster_wheel_mass: 0.02       # m_cw [kg]
  caster_wheel_spin_inertia: 2.25e-6  # J_c [kg m^2]: m_cw r_c^2 / 2
  caster_wheel_yaw_inertia: 1.365e-6  # I_cd [kg m^2]: m_cw (r_c^2 / 4 + w^2 / 12), w = 1.2 cm

motor:
  rotor_inertia: 5.4e-6         # J_m [kg m^2]: a NEMA-17 rotor
  gear_ratio: 4.0               # N [-]: a 4:1 gearbox, N^2 J_m = 8.64e-5 against N J_m = 2.16e-5

friction:
  axle_viscous: 2.0e-4          # c_w [N m s/rad]
  swivel_viscous: 1.0e-5        # c_s [N m s/rad]
  ground_mu: 0.7                # mu [-]

stepper:
  rotor_teeth: 50               # N_r [-]
  holding_torque: 0.40          # T_hold [N m]
  rated_current: 1.7            # I_rated [A RMS]
  phase_resistance: 1.5         # R [ohm]
  phase_inductance: 2.8e-3      # L [H]
  detent_torque: 0.015          # T_d [N m]
  damping: 5.0e-3               # b_m [N m s/rad]
  run_current: 1.0              # I_run [A RMS]: R sqrt(2) I_run = 2.1 V < V_s, so T_0(0) = T_hold I_run / I_rated
  supply_voltage: 12.0          # V_s [V]
