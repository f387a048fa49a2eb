manufacturer: Noisy Signals Ltd
notes: 'Drops with faults that bias k and c: each must be flagged.'
positions:
  front:
    model: T1
    size: 7.00-12
    mass_kg: 58.1
    drop_height_m: 0.25
    files:
    - clipped_delimited.csv
    - hum_delimited.csv
    - dropout_delimited.csv
    - clipped_pulse.txt
    - hum_pulse.txt
    - dropout_pulse.txt
  rear:
    model: T1
    size: 6.00-9
    mass_kg: 30.0
    drop_height_m: 0.25
    files:
    - clipped_uff58.uff
    - hum_uff58.uff
    - dropout_uff58.uff
    - clipped_uff58b.uff
    - hum_uff58b.uff
    - dropout_uff58b.uff
