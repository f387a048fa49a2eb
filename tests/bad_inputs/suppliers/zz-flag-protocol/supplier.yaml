manufacturer: Offprotocol Rubber
notes: Dropped from 0.40 m.
positions:
  front:
    model: OP
    size: 7.00-12
    mass_kg: 58.1
    drop_height_m: 0.4
    files:
    - front_drop1.uff
