geometry:
  wheel_radius: [0.04
