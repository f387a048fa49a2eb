# forkride study configuration. Every key is described, defaulted and bounded in
# workflow/schemas/config.schema.yaml; docs/configuration.md lists them all.

# Where supplier folders live (one folder per supplier, each with a supplier.yaml).
raw_data: raw_data

# Where the truck's measured test-track rides live: truck.yaml and the ride exports (docs/truck.md).
# Relative to the study's folder, as raw_data. Without that folder the configured vehicle below is used.
truck_data: truck

# Fail the run on the first rejected file or manifest instead of quarantining it.
strict: false

# Exports larger than this are refused before they are read.
max_file_mb: 64

# A supplier's drop test older than this (years, on the report's date) is flagged in the report.
max_test_age_years: 3

# Drop-test protocol the suppliers were asked to follow; departures are flagged, not refused.
protocol:
  drop_height_m: 0.25
  drop_height_tolerance_m: 0.05
  mass_tolerance_rel: 0.25
  natural_frequency_band_hz: [5.0, 200.0]   # outside: the fit is refused (units or sensitivity wrong)
  sanity_band_hz: [15.0, 60.0]              # outside: the fit is flagged
  max_ci_rel: 0.10                          # 95 % CI half-width / value above this: flagged
  max_repeat_spread_rel: 0.10               # std / mean of repeat drops above this: flagged
  max_nrmse: 0.15                           # waveform fit NRMSE above this: flagged
  max_method_disagreement_rel: 0.15         # waveform vs flight-time k or c differing more: flagged

# The paper's Table 1 tires: the reference row of the report, and the stand-in for a position
# a supplier did not test.
reference_tires:
  manufacturer: "Reference (paper Table 1)"
  front:
    model: "7.00-12"
    diameter_m: 0.640
    mass_kg: 58.1
    k_n_per_m: 2052917.617
    c_n_s_per_m: 2497.282
  rear:
    model: "6.00-9"
    diameter_m: 0.510
    mass_kg: 30.0
    k_n_per_m: 1570032.172
    c_n_s_per_m: 1661.452

# The truck (paper Table 3, TCM 25). Values the paper does not give are marked below.
vehicle:
  name: "TCM 25 counterbalance truck"
  wheelbase_m: 1.354            # NOT in the paper: implied by the 1.472 s rear delay at 0.92 m/s
  seat_behind_front_axle_m: 0.75  # NOT in the paper: driver's seat reference point along the body
  mount:                        # NOT in the paper: body-to-axle stiffness/damping (no suspension)
    k_front_n_per_m: 1.0e+8
    k_rear_n_per_m: 1.0e+8
    c_front_n_s_per_m: 2.0e+4
    c_rear_n_s_per_m: 2.0e+4
  # A stated seat for studies without a measured seat-pad ride: a suspension carrying the driver, e.g.
  # {natural_frequency_hz: 1.9, damping_ratio: 0.3, source: "EN 13490 data sheet"}. null: the seat is a
  # rigid point of the body, as in the paper.
  seat: null
  load_cases:
    unloaded:
      label: "No load"
      body_mass_kg: 3720.0
      cog_behind_front_axle_m: 0.52
      pitch_inertia_kg_m2: 1738.294
    loaded:
      label: "1,130 kg load"
      body_mass_kg: 4850.0
      cog_behind_front_axle_m: 0.18
      pitch_inertia_kg_m2: 2266.324

# The obstacle track (paper section 3 and Eq. 16).
road:
  model: eq16                 # eq16 (as printed) | pulse (from geometry) | rolling (wheel-centre path)
  harmonics: 200
  bar_height_m: 0.0045
  bar_width_m: 0.025
  bar_spacing_m: 0.7995       # 2 pi / 7.23 rad/s x 0.92 m/s
  speed_m_per_s: 0.92

# Simulation and analysis.
analysis:
  duration_s: 20.0
  fs_hz: 2000.0
  solver: steady_state        # steady_state (periodic, frequency domain) | from_rest (matrix exponential)
  comfort_band_hz: [2.5, 5.5]
  peak_band_hz: [4.0, 5.0]
  daily_exposure_h: 8.0
  rigid_mount: false           # true: body bolted to the axles (the limit of stiff mounts)

# Parametric study (paper Figs 12-13) and the k x c comfort map.
parametric:
  stiffness_factors: [0.5, 1.0, 1.5]
  damping_factors: [0.5, 1.0, 1.5]
  map_points: 60
  map_k_range_n_per_m: [0.5e+6, 4.0e+6]
  map_c_range_n_s_per_m: [0.5e+3, 4.0e+3]

# The ranking model (beyond the paper): tires that can only push (a wheel may leave the floor), a finite
# test track driven from rest at a range of speeds, and each tire's uncertainty carried by a seeded Monte
# Carlo to the rank. The paper's periodic model above stays as the paper's study (Figs 8-13).
ranking:
  track:
    bars: 8
    first_bar_m: 1.0
    spacing_m: 0.7995
    bar_height_m: 0.0045
    bar_width_m: 0.025
    spacing_jitter_rel: 0.0   # > 0: a new bar layout per Monte Carlo draw
    run_out_s: 3.0
    geometry: rolling         # rolling (the tire envelops the 25 mm bar) | point (Eq. 16's view)
    floor: none               # none | iso8608_a | iso8608_b (a seeded random floor under the bars)
  speeds_m_per_s: [0.70, 0.75, 0.80, 0.85, 0.92, 0.95, 1.00, 1.05, 1.10, 1.15, 1.20]
  fs_hz: 1000.0
  draws: 200
  seed: 2631
  tie_probability: 0.8        # two suppliers are told apart when one is better in at least 80 % of the draws
  map_points: 12
  uncertainty:                # relative; see the README for the formula
    transfer_k_rel: 0.03
    transfer_c_rel: 0.10
    single_drop_repeat_k_rel: 0.02
    single_drop_repeat_c_rel: 0.05
    reference_k_rel: 0.05
    reference_c_rel: 0.15

report:
  title: "Solid tire ride comfort comparison"
  organisation: ""
  prepared_by: ""
