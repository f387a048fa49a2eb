manufacturer: EuroPneu S.A.
notes: Fictional demo supplier, synthesised by scripts/make_demo_data.py.
positions:
  front:
    model: EP Ergo
    size: 7.00-12
    diameter_m: 0.64
    mass_kg: 58.1
    drop_height_m: 0.25
    files:
    - front_drop1.csv
    - front_drop2.csv
    - front_drop3.csv
