manufacturer: SoftGrip Elastomers
notes: Fictional demo supplier, synthesised by scripts/make_demo_data.py.
positions:
  front:
    model: SG Comfort
    size: 7.00-12
    diameter_m: 0.64
    mass_kg: 58.1
    drop_height_m: 0.25
    files:
    - front_drop1.uff
    - front_drop2.uff
  rear:
    model: SG Comfort
    size: 6.00-9
    diameter_m: 0.51
    mass_kg: 30.0
    drop_height_m: 0.25
    files:
    - rear_drop1.uff
    - rear_drop2.uff
