manufacturer: Inf
positions:
  front:
    model: Plain
    size: 7.00-12
    mass_kg: 58.1
    drop_height_m: -.inf
    files: [front_drop1.uff]
