manufacturer: Disagreeing Metadata Co
positions:
  front:
    model: T1
    size: 7.00-12
    mass_kg: 58.1
    drop_height_m: 0.25
    fs_hz: 2500
    files:
    - fs_header.csv
    - fs_time.csv
    - fs.txt
    - fs.uff
  rear:
    model: T1
    size: 6.00-9
    mass_kg: 30.0
    drop_height_m: 0.25
    units: g
    files:
    - units.txt
    - units.uff
