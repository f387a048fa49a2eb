manufacturer: Broken Exports Ltd
notes: One good drop per position; every other file is broken in one way.
positions:
  front:
    model: BX One
    size: 7.00-12
    mass_kg: 58.1
    drop_height_m: 0.25
    files:
    - front_good.csv
    - empty.csv
    - blank.csv
    - header_only.csv
    - truncated_row.csv
    - garbage.csv
    - latin1.csv
    - utf16.csv
    - nan.csv
    - inf.csv
    - non_monotonic.csv
    - gap.csv
    - rate_conflict.csv
    - absurd_rate.csv
    - unknown_unit.csv
    - no_unit.csv
    - time_in_hours.csv
    - interrupted.csv
    - not_an_export.csv
    - clipped.csv
    - units_g_but_si.csv
    - pulse_overrun.txt
    - pulse_truncated.txt
    - pulse_absurd_size.txt
    - pulse_volts.txt
    - pulse_slow.txt
    - pulse_nan.txt
    - pulse_non_monotonic.txt
    - pulse_no_impact.txt
    - pulse_garbage.txt
    - front_ends_mid_bounce.csv
    - front_good_copy.csv
    - a_folder
    - missing.csv
    - <img src=x onerror=alert(1)>.csv
    - ../tablone/front_drop1.csv
    - ../../../bait/secret.csv
    - /etc/passwd
    - C:\exports\front_drop1.csv
    - link_out.csv
    - huge.csv
    - loop.csv
    - "front\0.csv"
    - "ok.csv\n\e[2J\e[31mrejected everything.csv"
    - front_‮vsc.drop1.csv
    - front​_drop1.csv
    - two_rates.csv
  rear:
    model: BX One
    size: 6.00-9
    mass_kg: 30.0
    drop_height_m: 0.25
    units: m/s^2
    files:
    - rear_good.uff
    - uff_truncated.uff
    - uff_absurd_size.uff
    - uff_displacement.uff
    - uff_slow.uff
    - uff_frf.uff
    - uff_nan.uff
    - uff_clipped.uff
    - uffb_truncated.uff
    - uffb_absurd_size.uff
    - uffb_nan.uff
    - uffb_garbage.uff
    - uffb_single_impact.uff
    - rear_units_conflict.csv
