motor:
  gear_ratio: 2
