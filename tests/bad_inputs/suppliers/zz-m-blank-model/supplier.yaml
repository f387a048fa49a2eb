manufacturer: Blank Model
positions:
  front:
    model: ' '
    size: 7.00-12
    mass_kg: 58.1
    drop_height_m: 0.25
    files: [front_drop1.uff]
