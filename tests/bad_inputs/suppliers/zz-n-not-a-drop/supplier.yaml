manufacturer: Not A Drop Test Rigs
notes: 'Exports that are not drops of the stated wheels: each must be refused.'
positions:
  front:
    model: T1
    size: 7.00-12
    mass_kg: 58.1
    drop_height_m: 0.25
    files:
    - shaker_sine.csv
    - late_trigger.uff
    - mid_contact.uff
  rear:
    model: T1
    size: 6.00-9
    mass_kg: 30.0
    drop_height_m: 0.25
    files:
    - square_wave.uff
    - upside_down.txt
