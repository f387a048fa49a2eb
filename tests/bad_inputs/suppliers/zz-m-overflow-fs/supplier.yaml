manufacturer: Overflow
positions:
  front:
    model: Plain
    size: 7.00-12
    mass_kg: 58.1
    drop_height_m: 0.25
    fs_hz: 1.0e+999
    files: [front_drop1.uff]
