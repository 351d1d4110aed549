geometry:
  wheel_radius: 0.04
  track_width: 0.20
  com_offset: 0.02
  caster_pivot_offset: 0.10
  caster_trail: 0.02
  caster_wheel_radius: 0.0125
  com_height: 0.05
inertia:
  chassis_mass: 1.5
  chassis_yaw_inertia: 0.012
  wheel_mass: 0.06
  wheel_spin_inertia: 3.0e-06
  wheel_yaw_inertia: 2.5e-5
  fork_mass: 0.01
  fork_yaw_inertia: 1.0e-6
  caster_wheel_mass: 0.015
  caster_wheel_spin_inertia: 1.17e-6
  caster_wheel_yaw_inertia: 5.9e-7
