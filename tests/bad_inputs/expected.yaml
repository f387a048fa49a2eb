# Expected outcome of every item of the bad-input corpus, keyed by the item as it appears in
# results/quality.json (raw_data: raw_data). Written by make_corpus.py; do not edit by hand.
# stage: where it must be refused (reader: forkride.exports.readers.read; identify:
# forkride.identify.identify_record; signal: flagged by identify_record's signal checks;
# reference: manifest file check; manifest: load_manifest; folder: supplier discovery;
# quality: flagged across suppliers by compare.quality_items); accepted/flagged items must
# keep their results.
# reason: a substring of the reason; field: the InputError field.
# test_time: made by make_corpus.install() (symlinks, sparse files), not committed.
# unit_only: a variant of another case, left out of workflow runs (install(workflow=True)).
# A supplier refused at its manifest takes the same path through the workflow whatever
# the reason: its run holds one of each kind (schema, YAML safety, encoding, size and
# symlinks, numbers), the rest are unit only.
cases:
  raw_data/zz-bad-files/front_good.csv:
    case: zz-bad-files:front_good.csv
    supplier: zz-bad-files
    status: accepted
    reason: ''
    stage: accepted
    format: delimited
    what: 'good delimited export (rate in the header): must still be fitted'
    file: front_good.csv
    position: front
  raw_data/zz-bad-files/rear_good.uff:
    case: zz-bad-files:rear_good.uff
    supplier: zz-bad-files
    status: accepted
    reason: ''
    stage: accepted
    format: uff58b
    what: 'good UFF 58b export: must still be fitted'
    file: rear_good.uff
    position: rear
  raw_data/zz-bad-files/empty.csv:
    case: zz-bad-files:empty.csv
    supplier: zz-bad-files
    status: rejected
    reason: empty file
    stage: reader
    format: delimited
    what: zero bytes
    field: file
    file: empty.csv
    position: front
  raw_data/zz-bad-files/blank.csv:
    case: zz-bad-files:blank.csv
    supplier: zz-bad-files
    status: rejected
    reason: white space only
    stage: reader
    format: delimited
    what: only blank lines
    field: file
    file: blank.csv
    position: front
  raw_data/zz-bad-files/header_only.csv:
    case: zz-bad-files:header_only.csv
    supplier: zz-bad-files
    status: rejected
    reason: no numeric data rows
    stage: reader
    format: delimited
    what: 'truncated after the header: no data'
    field: data
    file: header_only.csv
    position: front
  raw_data/zz-bad-files/truncated_row.csv:
    case: zz-bad-files:truncated_row.csv
    supplier: zz-bad-files
    status: rejected
    reason: data row
    stage: reader
    format: delimited
    what: 'transfer cut off in the middle of a row: last row has no value'
    field: acceleration
    file: truncated_row.csv
    position: front
  raw_data/zz-bad-files/garbage.csv:
    case: zz-bad-files:garbage.csv
    supplier: zz-bad-files
    status: rejected
    reason: NUL bytes
    stage: reader
    format: delimited
    what: random binary bytes with a .csv name
    field: encoding
    file: garbage.csv
    position: front
  raw_data/zz-bad-files/latin1.csv:
    case: zz-bad-files:latin1.csv
    supplier: zz-bad-files
    status: rejected
    reason: not UTF-8
    stage: reader
    format: delimited
    what: Windows-1252/Latin-1 text (ü, ²) instead of UTF-8
    field: encoding
    file: latin1.csv
    position: front
  raw_data/zz-bad-files/utf16.csv:
    case: zz-bad-files:utf16.csv
    supplier: zz-bad-files
    status: rejected
    reason: NUL bytes
    stage: reader
    format: delimited
    what: UTF-16 text export (as some Windows tools save it)
    field: encoding
    file: utf16.csv
    position: front
  raw_data/zz-bad-files/nan.csv:
    case: zz-bad-files:nan.csv
    supplier: zz-bad-files
    status: rejected
    reason: NaN or infinite
    stage: reader
    format: delimited
    what: NaN in the acceleration column (logger dropout)
    field: acceleration
    file: nan.csv
    position: front
  raw_data/zz-bad-files/inf.csv:
    case: zz-bad-files:inf.csv
    supplier: zz-bad-files
    status: rejected
    reason: NaN or infinite
    stage: reader
    format: delimited
    what: '''inf'' in a tab-separated export'
    field: acceleration
    file: inf.csv
    position: front
  raw_data/zz-bad-files/non_monotonic.csv:
    case: zz-bad-files:non_monotonic.csv
    supplier: zz-bad-files
    status: rejected
    reason: non-monotonic time
    stage: reader
    format: delimited
    what: 'two rows swapped: time goes backwards'
    field: time
    file: non_monotonic.csv
    position: front
  raw_data/zz-bad-files/gap.csv:
    case: zz-bad-files:gap.csv
    supplier: zz-bad-files
    status: rejected
    reason: non-uniform sampling
    stage: reader
    format: delimited
    what: 50 ms of samples missing (time column jumps)
    field: time
    file: gap.csv
    position: front
  raw_data/zz-bad-files/rate_conflict.csv:
    case: zz-bad-files:rate_conflict.csv
    supplier: zz-bad-files
    status: rejected
    reason: the time column
    stage: reader
    format: delimited
    what: header says 2500 Hz, the time column 2000 Hz
    field: sample rate
    file: rate_conflict.csv
    position: front
  raw_data/zz-bad-files/absurd_rate.csv:
    case: zz-bad-files:absurd_rate.csv
    supplier: zz-bad-files
    status: rejected
    reason: outside 100 Hz
    stage: reader
    format: delimited
    what: header announces a 2 GHz sample rate, no time column
    field: sample rate
    file: absurd_rate.csv
    position: front
  raw_data/zz-bad-files/unknown_unit.csv:
    case: zz-bad-files:unknown_unit.csv
    supplier: zz-bad-files
    status: rejected
    reason: unknown acceleration unit
    stage: reader
    format: delimited
    what: acceleration in ft/s^2
    field: units
    file: unknown_unit.csv
    position: front
  raw_data/zz-bad-files/no_unit.csv:
    case: zz-bad-files:no_unit.csv
    supplier: zz-bad-files
    status: rejected
    reason: does not state the acceleration unit
    stage: reader
    format: delimited
    what: no unit anywhere, none in the manifest
    field: units
    file: no_unit.csv
    position: front
  raw_data/zz-bad-files/time_in_hours.csv:
    case: zz-bad-files:time_in_hours.csv
    supplier: zz-bad-files
    status: rejected
    reason: unknown time unit
    stage: reader
    format: delimited
    what: time column in hours
    field: time
    file: time_in_hours.csv
    position: front
  raw_data/zz-bad-files/interrupted.csv:
    case: zz-bad-files:interrupted.csv
    supplier: zz-bad-files
    status: rejected
    reason: non-numeric or malformed row
    stage: reader
    format: delimited
    what: a logger message in the middle of the data
    field: data
    file: interrupted.csv
    position: front
  raw_data/zz-bad-files/not_an_export.csv:
    case: zz-bad-files:not_an_export.csv
    supplier: zz-bad-files
    status: rejected
    reason: no numeric data rows
    stage: reader
    format: delimited
    what: an HTML login page saved instead of the export
    field: data
    file: not_an_export.csv
    position: front
  raw_data/zz-bad-files/clipped.csv:
    case: zz-bad-files:clipped.csv
    supplier: zz-bad-files
    status: rejected
    reason: clipped
    stage: identify
    format: delimited
    what: 'input range exceeded: impacts flat-topped at 55 % of the true peak'
    field: impacts
    file: clipped.csv
    position: front
  raw_data/zz-bad-files/units_g_but_si.csv:
    case: zz-bad-files:units_g_but_si.csv
    supplier: zz-bad-files
    status: rejected
    reason: wrong units
    stage: identify
    format: delimited
    what: header says g, values are m/s^2 (9.81 times too large)
    field: acceleration scale
    file: units_g_but_si.csv
    position: front
  raw_data/zz-bad-files/pulse_overrun.txt:
    case: zz-bad-files:pulse_overrun.txt
    supplier: zz-bad-files
    status: rejected
    reason: overloaded
    stage: reader
    format: pulse
    what: 'Overrun: True (overload during the drop)'
    field: Overrun
    file: pulse_overrun.txt
    position: front
  raw_data/zz-bad-files/pulse_truncated.txt:
    case: zz-bad-files:pulse_truncated.txt
    supplier: zz-bad-files
    status: rejected
    reason: the file has
    stage: reader
    format: pulse
    what: second half of the rows missing
    field: X-Axis size
    file: pulse_truncated.txt
    position: front
  raw_data/zz-bad-files/pulse_absurd_size.txt:
    case: zz-bad-files:pulse_absurd_size.txt
    supplier: zz-bad-files
    status: rejected
    reason: cannot be in a file
    stage: reader
    format: pulse
    what: header announces 9e11 samples
    field: X-Axis size
    file: pulse_absurd_size.txt
    position: front
  raw_data/zz-bad-files/pulse_volts.txt:
    case: zz-bad-files:pulse_volts.txt
    supplier: zz-bad-files
    status: rejected
    reason: unknown acceleration unit
    stage: reader
    format: pulse
    what: uncalibrated channel exported in volts
    field: units
    file: pulse_volts.txt
    position: front
  raw_data/zz-bad-files/pulse_slow.txt:
    case: zz-bad-files:pulse_slow.txt
    supplier: zz-bad-files
    status: rejected
    reason: outside 100 Hz
    stage: reader
    format: pulse
    what: 'X-Axis delta 0.05 s: a 20 Hz sample rate'
    field: sample rate
    file: pulse_slow.txt
    position: front
  raw_data/zz-bad-files/pulse_nan.txt:
    case: zz-bad-files:pulse_nan.txt
    supplier: zz-bad-files
    status: rejected
    reason: NaN or infinite
    stage: reader
    format: pulse
    what: NaN sample in a PULSE export
    field: acceleration
    file: pulse_nan.txt
    position: front
  raw_data/zz-bad-files/pulse_non_monotonic.txt:
    case: zz-bad-files:pulse_non_monotonic.txt
    supplier: zz-bad-files
    status: rejected
    reason: non-monotonic time
    stage: reader
    format: pulse
    what: two rows swapped
    field: time
    file: pulse_non_monotonic.txt
    position: front
  raw_data/zz-bad-files/pulse_no_impact.txt:
    case: zz-bad-files:pulse_no_impact.txt
    supplier: zz-bad-files
    status: rejected
    reason: no impact
    stage: identify
    format: pulse
    what: 'trigger fired but the wheel was never released: noise only'
    field: impacts
    file: pulse_no_impact.txt
    position: front
  raw_data/zz-bad-files/pulse_garbage.txt:
    case: zz-bad-files:pulse_garbage.txt
    supplier: zz-bad-files
    status: rejected
    reason: not UTF-8
    stage: reader
    format: pulse
    what: PULSE header followed by binary noise
    field: encoding
    file: pulse_garbage.txt
    position: front
  raw_data/zz-bad-files/uff_truncated.uff:
    case: zz-bad-files:uff_truncated.uff
    supplier: zz-bad-files
    status: rejected
    reason: &id001
    - cannot be in a file
    - truncated
    - the file has
    stage: reader
    format: uff58
    what: file cut in half during transfer
    field: num_pts
    file: uff_truncated.uff
    position: rear
  raw_data/zz-bad-files/uff_absurd_size.uff:
    case: zz-bad-files:uff_absurd_size.uff
    supplier: zz-bad-files
    status: rejected
    reason: cannot be in a file
    stage: reader
    format: uff58
    what: record 7 announces 2e9 samples
    field: num_pts
    file: uff_absurd_size.uff
    position: rear
  raw_data/zz-bad-files/uff_displacement.uff:
    case: zz-bad-files:uff_displacement.uff
    supplier: zz-bad-files
    status: rejected
    reason: not acceleration
    stage: reader
    format: uff58
    what: ordinate is displacement (spec data type 8)
    field: ordinate_spec_data_type
    file: uff_displacement.uff
    position: rear
  raw_data/zz-bad-files/uff_slow.uff:
    case: zz-bad-files:uff_slow.uff
    supplier: zz-bad-files
    status: rejected
    reason: outside 100 Hz
    stage: reader
    format: uff58
    what: 'abscissa increment 0.05 s: 20 Hz'
    field: sample rate
    file: uff_slow.uff
    position: rear
  raw_data/zz-bad-files/uff_frf.uff:
    case: zz-bad-files:uff_frf.uff
    supplier: zz-bad-files
    status: rejected
    reason: no dataset 58 time
    stage: reader
    format: uff58
    what: function type 4 (frequency response), not a time record
    field: func_type
    file: uff_frf.uff
    position: rear
  raw_data/zz-bad-files/uff_nan.uff:
    case: zz-bad-files:uff_nan.uff
    supplier: zz-bad-files
    status: rejected
    reason: NaN or infinite
    stage: reader
    format: uff58
    what: NaN written into the ASCII data
    field: acceleration
    file: uff_nan.uff
    position: rear
  raw_data/zz-bad-files/uff_clipped.uff:
    case: zz-bad-files:uff_clipped.uff
    supplier: zz-bad-files
    status: rejected
    reason: clipped
    stage: identify
    format: uff58
    what: impacts flat-topped at 60 % (input range exceeded)
    field: impacts
    file: uff_clipped.uff
    position: rear
  raw_data/zz-bad-files/uffb_truncated.uff:
    case: zz-bad-files:uffb_truncated.uff
    supplier: zz-bad-files
    status: rejected
    reason: *id001
    stage: reader
    format: uff58b
    what: binary data cut in half
    field: num_pts
    file: uffb_truncated.uff
    position: rear
  raw_data/zz-bad-files/uffb_absurd_size.uff:
    case: zz-bad-files:uffb_absurd_size.uff
    supplier: zz-bad-files
    status: rejected
    reason: cannot be in a file
    stage: reader
    format: uff58b
    what: record 7 announces 1e9 samples
    field: num_pts
    file: uffb_absurd_size.uff
    position: rear
  raw_data/zz-bad-files/uffb_nan.uff:
    case: zz-bad-files:uffb_nan.uff
    supplier: zz-bad-files
    status: rejected
    reason: NaN or infinite
    stage: reader
    format: uff58b
    what: NaN double in the binary data
    field: acceleration
    file: uffb_nan.uff
    position: rear
  raw_data/zz-bad-files/uffb_garbage.uff:
    case: zz-bad-files:uffb_garbage.uff
    supplier: zz-bad-files
    status: rejected
    reason: truncated or malformed
    stage: reader
    format: uff58b
    what: 58b marker followed by random bytes
    field: UFF header
    file: uffb_garbage.uff
    position: rear
  raw_data/zz-bad-files/uffb_single_impact.uff:
    case: zz-bad-files:uffb_single_impact.uff
    supplier: zz-bad-files
    status: rejected
    reason: 1 impact(s) found
    stage: identify
    format: uff58b
    what: 'recording stopped 0.4 s after release: one impact only'
    field: impacts
    file: uffb_single_impact.uff
    position: rear
  raw_data/zz-bad-files/rear_units_conflict.csv:
    case: zz-bad-files:rear_units_conflict.csv
    supplier: zz-bad-files
    status: rejected
    reason:
    - but 'm/s^2' was given
    - disagree
    stage: reader
    format: delimited
    what: file says g, the manifest says m/s^2 for the rear tire
    field: units
    file: rear_units_conflict.csv
    position: rear
  raw_data/zz-bad-files/front_ends_mid_bounce.csv:
    case: zz-bad-files:front_ends_mid_bounce.csv
    supplier: zz-bad-files
    status: accepted
    reason: ''
    stage: accepted
    format: delimited
    what: 'good record 1.0 s long that ends during a bounce: accepted (never a crash)'
    file: front_ends_mid_bounce.csv
    position: front
  raw_data/zz-bad-files/front_good_copy.csv:
    case: zz-bad-files:front_good_copy.csv
    supplier: zz-bad-files
    status: rejected
    reason: duplicate of
    stage: reference
    format: reference
    what: the good front export again under another name
    file: front_good_copy.csv
    position: front
  raw_data/zz-bad-files/a_folder:
    case: zz-bad-files:a_folder
    supplier: zz-bad-files
    status: rejected
    reason: not a regular file
    stage: reference
    format: reference
    what: a folder named as an export
    file: a_folder
    position: front
  raw_data/zz-bad-files/missing.csv:
    case: zz-bad-files:missing.csv
    supplier: zz-bad-files
    status: rejected
    reason: file not found
    stage: reference
    format: reference
    what: named in the manifest, never sent
    file: missing.csv
    position: front
  raw_data/zz-bad-files/<img src=x onerror=alert(1)>.csv:
    case: zz-bad-files:<img src=x onerror=alert(1)>.csv
    supplier: zz-bad-files
    status: rejected
    reason: file not found
    stage: reference
    format: reference
    what: hostile file name (must appear escaped)
    file: <img src=x onerror=alert(1)>.csv
    position: front
  ../tablone/front_drop1.csv:
    case: zz-bad-files:../tablone/front_drop1.csv
    supplier: zz-bad-files
    status: rejected
    reason: '''..'''
    stage: reference
    format: reference
    what: another supplier's file
    file: ../tablone/front_drop1.csv
    position: front
  ../../../bait/secret.csv:
    case: zz-bad-files:../../../bait/secret.csv
    supplier: zz-bad-files
    status: rejected
    reason: '''..'''
    stage: reference
    format: reference
    what: climbs out of the repository to a bait file
    file: ../../../bait/secret.csv
    position: front
  /etc/passwd:
    case: zz-bad-files:/etc/passwd
    supplier: zz-bad-files
    status: rejected
    reason: absolute paths
    stage: reference
    format: reference
    what: absolute path
    file: /etc/passwd
    position: front
  C:\exports\front_drop1.csv:
    case: zz-bad-files:C:\exports\front_drop1.csv
    supplier: zz-bad-files
    status: rejected
    reason: absolute paths
    stage: reference
    format: reference
    what: Windows absolute path
    file: C:\exports\front_drop1.csv
    position: front
  raw_data/zz-bad-files/link_out.csv:
    case: zz-bad-files:link_out.csv
    supplier: zz-bad-files
    status: rejected
    reason: symlink leads outside
    stage: reference
    format: reference
    what: symlink to a valid export outside the data folder (made at install)
    file: link_out.csv
    position: front
    test_time: true
  raw_data/zz-bad-files/huge.csv:
    case: zz-bad-files:huge.csv
    supplier: zz-bad-files
    status: rejected
    reason: above the 64 MiB cap
    stage: reference
    format: reference
    what: sparse file of 65 MiB (made at install)
    file: huge.csv
    position: front
    test_time: true
  raw_data/zz-bad-files/loop.csv:
    case: zz-bad-files:loop.csv
    supplier: zz-bad-files
    status: rejected
    reason: symlink loop
    stage: reference
    format: reference
    what: a file that is a symlink to itself (made at install)
    file: loop.csv
    position: front
    test_time: true
  front\x00.csv:
    case: zz-bad-files:front\x00.csv
    supplier: zz-bad-files
    status: rejected
    reason: control characters
    stage: reference
    format: reference
    what: file name holding a NUL byte
    file: front\x00.csv
    position: front
  ok.csv\n\x1b[2J\x1b[31mrejected everything.csv:
    case: zz-bad-files:ok.csv\n\x1b[2J\x1b[31mrejected everything.csv
    supplier: zz-bad-files
    status: rejected
    reason: control characters
    stage: reference
    format: reference
    what: file name with a newline and ANSI escapes (clear screen, red)
    file: ok.csv\n\x1b[2J\x1b[31mrejected everything.csv
    position: front
  front_<U+202E>vsc.drop1.csv:
    case: zz-bad-files:front_<U+202E>vsc.drop1.csv
    supplier: zz-bad-files
    status: rejected
    reason: bidirectional control characters
    stage: reference
    format: reference
    what: 'file name with a right-to-left override (U+202E): shown reversed'
    file: front_<U+202E>vsc.drop1.csv
    position: front
  front<U+200B>_drop1.csv:
    case: zz-bad-files:front<U+200B>_drop1.csv
    supplier: zz-bad-files
    status: rejected
    reason: zero-width characters
    stage: reference
    format: reference
    what: file name with a zero-width space
    file: front<U+200B>_drop1.csv
    position: front
  raw_data/zz-bad-files/two_rates.csv:
    case: zz-bad-files:two_rates.csv
    supplier: zz-bad-files
    status: rejected
    reason: disagree
    stage: reader
    format: delimited
    what: header states 2000 Hz and also a 480 us interval (2083 Hz)
    file: two_rates.csv
    position: front
  raw_data/zz-bad-files/supplier.yaml:
    case: zz-bad-files
    supplier: zz-bad-files
    status: accepted
    reason: ''
    stage: manifest
    format: manifest
    what: 'a valid manifest listing bad files: accepted, the files are refused one by one'
  raw_data/zz-m-missing-field/supplier.yaml:
    case: zz-m-missing-field
    supplier: zz-m-missing-field
    status: rejected
    reason: '''manufacturer'' is a required'
    stage: manifest
    format: manifest
    what: manufacturer missing
    field: (top level)
  raw_data/zz-m-missing-files/supplier.yaml:
    case: zz-m-missing-files
    supplier: zz-m-missing-files
    status: rejected
    reason: '''files'' is a required'
    stage: manifest
    format: manifest
    what: position without files
    field: positions.front
    unit_only: true
  raw_data/zz-m-extra-field/supplier.yaml:
    case: zz-m-extra-field
    supplier: zz-m-extra-field
    status: rejected
    reason: Additional properties are not allowed
    stage: manifest
    format: manifest
    what: unknown top-level field
    field: (top level)
    unit_only: true
  raw_data/zz-m-extra-position-field/supplier.yaml:
    case: zz-m-extra-position-field
    supplier: zz-m-extra-position-field
    status: rejected
    reason: Additional properties are not allowed
    stage: manifest
    format: manifest
    what: unknown field in a position
    field: positions.front
    unit_only: true
  raw_data/zz-m-wrong-type/supplier.yaml:
    case: zz-m-wrong-type
    supplier: zz-m-wrong-type
    status: rejected
    reason: is not of type 'number'
    stage: manifest
    format: manifest
    what: mass as text with unit
    field: positions.front.mass_kg
    unit_only: true
  raw_data/zz-m-files-not-list/supplier.yaml:
    case: zz-m-files-not-list
    supplier: zz-m-files-not-list
    status: rejected
    reason: is not of type 'array'
    stage: manifest
    format: manifest
    what: files as a string, not a list
    field: positions.front.files
    unit_only: true
  raw_data/zz-m-negative-mass/supplier.yaml:
    case: zz-m-negative-mass
    supplier: zz-m-negative-mass
    status: rejected
    reason: less than or equal to the minimum
    stage: manifest
    format: manifest
    what: negative mass
    field: positions.front.mass_kg
    unit_only: true
  raw_data/zz-m-unknown-position/supplier.yaml:
    case: zz-m-unknown-position
    supplier: zz-m-unknown-position
    status: rejected
    reason: '''middle'' was unexpected'
    stage: manifest
    format: manifest
    what: position 'middle'
    field: positions
    unit_only: true
  raw_data/zz-m-no-positions/supplier.yaml:
    case: zz-m-no-positions
    supplier: zz-m-no-positions
    status: rejected
    reason: should be non-empty
    stage: manifest
    format: manifest
    what: no tested tire at all
    field: positions
    unit_only: true
  raw_data/zz-m-bad-units/supplier.yaml:
    case: zz-m-bad-units
    supplier: zz-m-bad-units
    status: rejected
    reason: is not one of
    stage: manifest
    format: manifest
    what: manifest unit not in the allowed list
    field: positions.front.units
    unit_only: true
  raw_data/zz-m-python-tag/supplier.yaml:
    case: zz-m-python-tag
    supplier: zz-m-python-tag
    status: rejected
    reason: could not determine a constructor
    stage: manifest
    format: manifest
    what: '!!python/object/apply tag (code execution if loaded unsafely)'
    field: YAML
  raw_data/zz-m-custom-tag/supplier.yaml:
    case: zz-m-custom-tag
    supplier: zz-m-custom-tag
    status: rejected
    reason: could not determine a constructor
    stage: manifest
    format: manifest
    what: custom !include tag
    field: YAML
    unit_only: true
  raw_data/zz-m-duplicate-key/supplier.yaml:
    case: zz-m-duplicate-key
    supplier: zz-m-duplicate-key
    status: rejected
    reason: duplicate key
    stage: manifest
    format: manifest
    what: manufacturer given twice
    field: YAML
    unit_only: true
  raw_data/zz-m-not-utf8/supplier.yaml:
    case: zz-m-not-utf8
    supplier: zz-m-not-utf8
    status: rejected
    reason: not UTF-8
    stage: manifest
    format: manifest
    what: Latin-1 manifest
    field: encoding
  raw_data/zz-m-binary/supplier.yaml:
    case: zz-m-binary
    supplier: zz-m-binary
    status: rejected
    reason: not UTF-8
    stage: manifest
    format: manifest
    what: a PNG image saved as supplier.yaml
    field: encoding
    unit_only: true
  raw_data/zz-m-empty/supplier.yaml:
    case: zz-m-empty
    supplier: zz-m-empty
    status: rejected
    reason: expected a mapping
    stage: manifest
    format: manifest
    what: empty manifest
    field: supplier.yaml
    unit_only: true
  raw_data/zz-m-list/supplier.yaml:
    case: zz-m-list
    supplier: zz-m-list
    status: rejected
    reason: expected a mapping
    stage: manifest
    format: manifest
    what: a YAML list, not a mapping
    field: supplier.yaml
    unit_only: true
  raw_data/zz-m-unclosed/supplier.yaml:
    case: zz-m-unclosed
    supplier: zz-m-unclosed
    status: rejected
    reason: only plain YAML
    stage: manifest
    format: manifest
    what: YAML syntax error
    field: YAML
    unit_only: true
  raw_data/zz-m-alias-bomb/supplier.yaml:
    case: zz-m-alias-bomb
    supplier: zz-m-alias-bomb
    status: rejected
    reason:
    - alias
    - anchor
    - is not of type 'string'
    stage: manifest
    format: manifest
    what: 'YAML alias expansion (''billion laughs'', 10^7 strings from a few hundred bytes): must be refused quickly and in
      little memory'
  raw_data/zz-m-no-manifest/supplier.yaml:
    case: zz-m-no-manifest
    supplier: zz-m-no-manifest
    status: rejected
    reason: manifest not found
    stage: manifest
    format: manifest
    what: exports sent without a supplier.yaml
    field: supplier.yaml
  raw_data/zz-m-symlink-manifest/supplier.yaml:
    case: zz-m-symlink-manifest
    supplier: zz-m-symlink-manifest
    status: rejected
    reason: symlink leading outside
    stage: manifest
    format: manifest
    what: supplier.yaml is a symlink to a bait file outside (made at install)
    field: supplier.yaml
    test_time: true
  raw_data/zz-m-oversized/supplier.yaml:
    case: zz-m-oversized
    supplier: zz-m-oversized
    status: rejected
    reason: manifest larger than
    stage: manifest
    format: manifest
    what: a 300 KiB supplier.yaml (made at install)
    field: supplier.yaml
    test_time: true
  raw_data/zz-m-deep-notes/supplier.yaml:
    case: zz-m-deep-notes
    supplier: zz-m-deep-notes
    status: rejected
    reason: nested deeper than
    stage: manifest
    format: manifest
    what: notes nested 3,000 levels deep (RecursionError)
    field: YAML
    unit_only: true
  raw_data/zz-m-deep-block/supplier.yaml:
    case: zz-m-deep-block
    supplier: zz-m-deep-block
    status: rejected
    reason: nested deeper than
    stage: manifest
    format: manifest
    what: block mappings nested 400 levels deep
    field: YAML
    unit_only: true
  raw_data/zz-m-many-nodes/supplier.yaml:
    case: zz-m-many-nodes
    supplier: zz-m-many-nodes
    status: rejected
    reason: nodes
    stage: manifest
    format: manifest
    what: a list of 1,500 items (bounded number of YAML nodes)
    field: YAML
    unit_only: true
  raw_data/zz-m-deep-flow/supplier.yaml:
    case: zz-m-deep-flow
    supplier: zz-m-deep-flow
    status: rejected
    reason: nested deeper than
    stage: manifest
    format: manifest
    what: 20,000 unclosed brackets (quadratic in the YAML scanner)
    field: YAML
    unit_only: true
  raw_data/zz-m-list-key/supplier.yaml:
    case: zz-m-list-key
    supplier: zz-m-list-key
    status: rejected
    reason: mapping key is a list
    stage: manifest
    format: manifest
    what: 'a YAML mapping key that is a list (TypeError: unhashable)'
    field: YAML
    unit_only: true
  raw_data/zz-m-map-key/supplier.yaml:
    case: zz-m-map-key
    supplier: zz-m-map-key
    status: rejected
    reason: mapping key is a mapping
    stage: manifest
    format: manifest
    what: a YAML mapping key that is a mapping
    field: YAML
    unit_only: true
  raw_data/zz-m-int-key/supplier.yaml:
    case: zz-m-int-key
    supplier: zz-m-int-key
    status: rejected
    reason: keys must be plain text
    stage: manifest
    format: manifest
    what: an integer mapping key
    field: YAML
    unit_only: true
  raw_data/zz-m-nan-diameter/supplier.yaml:
    case: zz-m-nan-diameter
    supplier: zz-m-nan-diameter
    status: rejected
    reason: not a finite number
    stage: manifest
    format: manifest
    what: 'diameter_m: .nan (passes the bounds, fails the ride job)'
    field: positions.front.diameter_m
  raw_data/zz-m-nan-mass/supplier.yaml:
    case: zz-m-nan-mass
    supplier: zz-m-nan-mass
    status: rejected
    reason: not a finite number
    stage: manifest
    format: manifest
    what: 'mass_kg: .nan (was ''ufunc isfinite not supported'')'
    field: positions.front.mass_kg
    unit_only: true
  raw_data/zz-m-inf-height/supplier.yaml:
    case: zz-m-inf-height
    supplier: zz-m-inf-height
    status: rejected
    reason: not a finite number
    stage: manifest
    format: manifest
    what: 'drop_height_m: -.inf'
    field: positions.front.drop_height_m
    unit_only: true
  raw_data/zz-m-overflow-fs/supplier.yaml:
    case: zz-m-overflow-fs
    supplier: zz-m-overflow-fs
    status: rejected
    reason: not a finite number
    stage: manifest
    format: manifest
    what: 'fs_hz: 1.0e+999 (reads as infinity)'
    field: positions.front.fs_hz
    unit_only: true
  raw_data/zz-m-blank-name/supplier.yaml:
    case: zz-m-blank-name
    supplier: zz-m-blank-name
    status: rejected
    reason: is blank
    stage: manifest
    format: manifest
    what: manufacturer name of three spaces
    field: manufacturer
    unit_only: true
  raw_data/zz-m-invisible-name/supplier.yaml:
    case: zz-m-invisible-name
    supplier: zz-m-invisible-name
    status: rejected
    reason: is blank
    stage: manifest
    format: manifest
    what: manufacturer name of zero-width characters only
    field: manufacturer
    unit_only: true
  raw_data/zz-m-blank-model/supplier.yaml:
    case: zz-m-blank-model
    supplier: zz-m-blank-model
    status: rejected
    reason: is blank
    stage: manifest
    format: manifest
    what: tire model of one space
    field: positions.front.model
    unit_only: true
  raw_data/zz-hostile-html/supplier.yaml:
    case: zz-hostile-html
    supplier: zz-hostile-html
    status: accepted
    reason: ''
    stage: manifest
    format: manifest
    what: 'hostile HTML/CSS/template text in the manifest: accepted, shown escaped, nothing fetched'
  raw_data/zz-hostile-html/front_drop1.uff:
    case: zz-hostile-html:front_drop1.uff
    supplier: zz-hostile-html
    status: accepted
    reason: ''
    stage: accepted
    format: uff58b
    what: good export of a hostile supplier
    file: front_drop1.uff
    position: front
  raw_data/zz-hostile-css/supplier.yaml:
    case: zz-hostile-css
    supplier: zz-hostile-css
    status: accepted
    reason: ''
    stage: manifest
    format: manifest
    what: 'hostile HTML/CSS/template text in the manifest: accepted, shown escaped, nothing fetched'
  raw_data/zz-hostile-css/front_drop1.uff:
    case: zz-hostile-css:front_drop1.uff
    supplier: zz-hostile-css
    status: accepted
    reason: ''
    stage: accepted
    format: uff58b
    what: good export of a hostile supplier
    file: front_drop1.uff
    position: front
  raw_data/ACME Tyres & Co:
    case: ACME Tyres & Co
    supplier: ACME Tyres & Co
    status: rejected
    reason: not a safe slug
    stage: folder
    format: manifest
    what: supplier folder name with capitals, spaces and '&'
  raw_data/zz-linked-supplier:
    case: zz-linked-supplier
    supplier: zz-linked-supplier
    status: rejected
    reason: symlink leading outside
    stage: folder
    format: manifest
    what: supplier folder is a symlink to a bait folder outside the data folder (made at install)
    test_time: true
  raw_data/zz-flag-protocol/supplier.yaml:
    case: zz-flag-protocol
    supplier: zz-flag-protocol
    status: accepted
    reason: ''
    stage: manifest
    format: manifest
    what: manifest of a supplier off the protocol
  raw_data/zz-flag-protocol/front_drop1.uff:
    case: zz-flag-protocol:front_drop1.uff
    supplier: zz-flag-protocol
    status: accepted
    reason: ''
    stage: accepted
    format: uff58b
    what: good export, 80 kg dropped from 0.40 m
    file: front_drop1.uff
    position: front
  zz-flag-protocol front tire:
    case: zz-flag-protocol:flagged
    supplier: zz-flag-protocol
    status: flagged
    reason: departs from the protocol
    stage: flagged
    format: uff58b
    what: drop height 0.40 m against the protocol 0.25 m
    position: front
  raw_data/zz-s-signal/clipped_delimited.csv:
    case: zz-s-signal:clipped_delimited.csv
    supplier: zz-s-signal
    status: flagged
    reason: clipped
    stage: signal
    format: delimited
    what: clipped at 80 % of its first peak, noise on top (no flat top) (delimited)
    file: clipped_delimited.csv
    position: front
  raw_data/zz-s-signal/hum_delimited.csv:
    case: zz-s-signal:hum_delimited.csv
    supplier: zz-s-signal
    status: flagged
    reason: line of
    stage: signal
    format: delimited
    what: 0.5 g of 50 Hz mains hum (delimited)
    file: hum_delimited.csv
    position: front
  raw_data/zz-s-signal/dropout_delimited.csv:
    case: zz-s-signal:dropout_delimited.csv
    supplier: zz-s-signal
    status: flagged
    reason: dropout
    stage: signal
    format: delimited
    what: one -200 g dropout sample (was read as an inverted sensor) (delimited)
    file: dropout_delimited.csv
    position: front
  raw_data/zz-s-signal/clipped_pulse.txt:
    case: zz-s-signal:clipped_pulse.txt
    supplier: zz-s-signal
    status: flagged
    reason: clipped
    stage: signal
    format: pulse
    what: clipped at 80 % of its first peak, noise on top (no flat top) (pulse)
    file: clipped_pulse.txt
    position: front
  raw_data/zz-s-signal/hum_pulse.txt:
    case: zz-s-signal:hum_pulse.txt
    supplier: zz-s-signal
    status: flagged
    reason: line of
    stage: signal
    format: pulse
    what: 0.5 g of 50 Hz mains hum (pulse)
    file: hum_pulse.txt
    position: front
  raw_data/zz-s-signal/dropout_pulse.txt:
    case: zz-s-signal:dropout_pulse.txt
    supplier: zz-s-signal
    status: flagged
    reason: dropout
    stage: signal
    format: pulse
    what: one -200 g dropout sample (was read as an inverted sensor) (pulse)
    file: dropout_pulse.txt
    position: front
  raw_data/zz-s-signal/clipped_uff58.uff:
    case: zz-s-signal:clipped_uff58.uff
    supplier: zz-s-signal
    status: flagged
    reason: clipped
    stage: signal
    format: uff58
    what: clipped at 80 % of its first peak, noise on top (no flat top) (uff58)
    file: clipped_uff58.uff
    position: rear
  raw_data/zz-s-signal/hum_uff58.uff:
    case: zz-s-signal:hum_uff58.uff
    supplier: zz-s-signal
    status: flagged
    reason: line of
    stage: signal
    format: uff58
    what: 0.5 g of 50 Hz mains hum (uff58)
    file: hum_uff58.uff
    position: rear
  raw_data/zz-s-signal/dropout_uff58.uff:
    case: zz-s-signal:dropout_uff58.uff
    supplier: zz-s-signal
    status: flagged
    reason: dropout
    stage: signal
    format: uff58
    what: one -200 g dropout sample (was read as an inverted sensor) (uff58)
    file: dropout_uff58.uff
    position: rear
  raw_data/zz-s-signal/clipped_uff58b.uff:
    case: zz-s-signal:clipped_uff58b.uff
    supplier: zz-s-signal
    status: flagged
    reason: clipped
    stage: signal
    format: uff58b
    what: clipped at 80 % of its first peak, noise on top (no flat top) (uff58b)
    file: clipped_uff58b.uff
    position: rear
  raw_data/zz-s-signal/hum_uff58b.uff:
    case: zz-s-signal:hum_uff58b.uff
    supplier: zz-s-signal
    status: flagged
    reason: line of
    stage: signal
    format: uff58b
    what: 0.5 g of 50 Hz mains hum (uff58b)
    file: hum_uff58b.uff
    position: rear
  raw_data/zz-s-signal/dropout_uff58b.uff:
    case: zz-s-signal:dropout_uff58b.uff
    supplier: zz-s-signal
    status: flagged
    reason: dropout
    stage: signal
    format: uff58b
    what: one -200 g dropout sample (was read as an inverted sensor) (uff58b)
    file: dropout_uff58b.uff
    position: rear
  raw_data/zz-s-signal/supplier.yaml:
    case: zz-s-signal
    supplier: zz-s-signal
    status: accepted
    reason: ''
    stage: manifest
    format: manifest
    what: manifest of the signal-fault supplier
  zz-s-signal front tire:
    case: zz-s-signal:front tire
    supplier: zz-s-signal
    status: flagged
    reason: differ by
    stage: flagged
    format: quality
    what: the waveform fit and the flight-time restitution disagree (protocol.max_method_disagreement_rel)
    position: front
  zz-s-signal rear tire:
    case: zz-s-signal:rear tire
    supplier: zz-s-signal
    status: flagged
    reason: differ by
    stage: flagged
    format: quality
    what: the waveform fit and the flight-time restitution disagree (protocol.max_method_disagreement_rel)
    position: rear
  raw_data/zz-r-disagree/fs_header.csv:
    case: zz-r-disagree:fs_header.csv
    supplier: zz-r-disagree
    status: rejected
    reason: disagree
    stage: reader
    format: delimited
    what: header 2000 Hz, manifest fs_hz 2500
    file: fs_header.csv
    position: front
    unit_only: true
  raw_data/zz-r-disagree/fs_time.csv:
    case: zz-r-disagree:fs_time.csv
    supplier: zz-r-disagree
    status: rejected
    reason: disagree
    stage: reader
    format: delimited
    what: time column 2000 Hz, manifest fs_hz 2500
    file: fs_time.csv
    position: front
    unit_only: true
  raw_data/zz-r-disagree/fs.txt:
    case: zz-r-disagree:fs.txt
    supplier: zz-r-disagree
    status: rejected
    reason: disagree
    stage: reader
    format: pulse
    what: X-Axis delta 0.5 ms (2000 Hz), manifest fs_hz 2500
    file: fs.txt
    position: front
    unit_only: true
  raw_data/zz-r-disagree/fs.uff:
    case: zz-r-disagree:fs.uff
    supplier: zz-r-disagree
    status: rejected
    reason: disagree
    stage: reader
    format: uff58b
    what: abscissa 2000 Hz, manifest fs_hz 2500
    file: fs.uff
    position: front
    unit_only: true
  raw_data/zz-r-disagree/units.txt:
    case: zz-r-disagree:units.txt
    supplier: zz-r-disagree
    status: rejected
    reason: disagree
    stage: reader
    format: pulse
    what: file states m/s^2, the manifest says g
    file: units.txt
    position: rear
    unit_only: true
  raw_data/zz-r-disagree/units.uff:
    case: zz-r-disagree:units.uff
    supplier: zz-r-disagree
    status: rejected
    reason: disagree
    stage: reader
    format: uff58
    what: file states m/s^2, the manifest says g
    file: units.uff
    position: rear
    unit_only: true
  raw_data/zz-r-disagree/supplier.yaml:
    case: zz-r-disagree
    supplier: zz-r-disagree
    status: accepted
    reason: ''
    stage: manifest
    format: manifest
    what: manifest whose fs_hz and units disagree with the files
    unit_only: true
  raw_data/zz-q-zero-width/supplier.yaml:
    case: zz-q-zero-width
    supplier: zz-q-zero-width
    status: flagged
    reason: same name as supplier softgrip
    stage: quality
    format: manifest
    what: a zero-width space makes a second 'SoftGrip Elastomers' (demo supplier)
  raw_data/zz-q-same-name/supplier.yaml:
    case: zz-q-same-name
    supplier: zz-q-same-name
    status: flagged
    reason: same name as supplier duraroll
    stage: quality
    format: manifest
    what: another folder claiming DuraRoll GmbH (case, non-breaking and doubled spaces)
    unit_only: true
  raw_data/zz-q-rtl-override/supplier.yaml:
    case: zz-q-rtl-override
    supplier: zz-q-rtl-override
    status: flagged
    reason: bidirectional control characters
    stage: quality
    format: manifest
    what: 'manufacturer with a right-to-left override (U+202E): shown as <U+202E>, flagged'
  raw_data/zz-q-copied-exports/front_drop1.uff:
    case: zz-q-copied-exports
    supplier: zz-q-copied-exports
    status: flagged
    reason: byte-for-byte the same as
    stage: quality
    format: manifest
    what: byte-for-byte copy of another supplier's export
  raw_data/zz-n-not-a-drop/shaker_sine.csv:
    case: zz-n-not-a-drop:shaker_sine.csv
    supplier: zz-n-not-a-drop
    status: rejected
    reason: gain energy
    stage: identify
    format: delimited
    what: 'a shaker''s 30 Hz, 2 g sine with noise: no drop at all'
    field: restitution
    file: shaker_sine.csv
    position: front
  raw_data/zz-n-not-a-drop/late_trigger.uff:
    case: zz-n-not-a-drop:late_trigger.uff
    supplier: zz-n-not-a-drop
    status: rejected
    reason: first impact missing
    stage: identify
    format: uff58b
    what: 'trigger 60 ms after the first lift-off: the first impact is missing'
    field: free fall
    file: late_trigger.uff
    position: front
  raw_data/zz-n-not-a-drop/mid_contact.uff:
    case: zz-n-not-a-drop:mid_contact.uff
    supplier: zz-n-not-a-drop
    status: rejected
    reason: starts inside a contact
    stage: identify
    format: uff58b
    what: trigger inside the first contact
    field: first impact
    file: mid_contact.uff
    position: front
  raw_data/zz-n-not-a-drop/square_wave.uff:
    case: zz-n-not-a-drop:square_wave.uff
    supplier: zz-n-not-a-drop
    status: rejected
    reason:
    - gain energy
    - no impact
    - impact(s) found
    - point downwards
    stage: identify
    format: uff58b
    what: a 12 Hz, 3 g square wave
    file: square_wave.uff
    position: rear
  raw_data/zz-n-not-a-drop/upside_down.txt:
    case: zz-n-not-a-drop:upside_down.txt
    supplier: zz-n-not-a-drop
    status: rejected
    reason: point downwards
    stage: identify
    format: pulse
    what: a drop recorded upside down
    field: polarity
    file: upside_down.txt
    position: rear
  raw_data/zz-n-not-a-drop/supplier.yaml:
    case: zz-n-not-a-drop
    supplier: zz-n-not-a-drop
    status: accepted
    reason: ''
    stage: manifest
    format: manifest
    what: manifest of the supplier whose exports are not drops
  raw_data/.hidden-supplier:
    case: .hidden-supplier
    supplier: .hidden-supplier
    status: skipped
    reason: hidden entry
    stage: folder
    format: manifest
    what: a hidden folder (name starting with '.') is skipped, and said so
  raw_data/zz-stray-notes.txt:
    case: zz-stray-notes.txt
    supplier: zz-stray-notes.txt
    status: skipped
    reason: not a supplier folder
    stage: folder
    format: manifest
    what: a stray file in raw_data/ is skipped, and said so
  raw_data/zz-loop:
    case: zz-loop
    supplier: zz-loop
    status: rejected
    reason: symlink loop
    stage: folder
    format: manifest
    what: a supplier entry that is a symlink to itself (made at install)
    test_time: true
  raw_data/zz-sibling-link:
    case: zz-sibling-link
    supplier: zz-sibling-link
    status: rejected
    reason: not an independent supplier
    stage: folder
    format: manifest
    what: a supplier folder that is a symlink to a sibling supplier (made at install)
    test_time: true
