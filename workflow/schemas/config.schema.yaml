$schema: "https://json-schema.org/draft/2020-12/schema"
title: config.yaml
description: The forkride study. Defaults reproduce the paper's case study.
type: object
additionalProperties: false
$defs:
  positive: {type: number, exclusiveMinimum: 0}
  band:
    type: array
    items: {type: number, minimum: 0}
    minItems: 2
    maxItems: 2
  tire:
    type: object
    additionalProperties: false
    required: [model, diameter_m, mass_kg, k_n_per_m, c_n_s_per_m]
    properties:
      model: {type: string, description: Tire size or model shown in the report.}
      diameter_m: {type: number, description: Outer diameter in m., exclusiveMinimum: 0.1, maximum: 2.0}
      mass_kg: {type: number, description: Wheel-and-tire mass in kg (unsprung mass)., exclusiveMinimum: 0, maximum: 1000}
      k_n_per_m: {type: number, description: Tire vertical stiffness in N/m., exclusiveMinimum: 0, maximum: 1.0e+9}
      c_n_s_per_m: {type: number, description: Tire vertical damping in N s/m., minimum: 0, maximum: 1.0e+6}
  load_case:
    type: object
    additionalProperties: false
    required: [label, body_mass_kg, cog_behind_front_axle_m, pitch_inertia_kg_m2]
    properties:
      label: {type: string, description: Name of the load case in the report.}
      body_mass_kg: {type: number, description: Body (sprung) mass incl. load in kg (paper Table 3)., exclusiveMinimum: 0, maximum: 100000}
      cog_behind_front_axle_m: {type: number, description: Centre of gravity behind the front wheel centre in m (paper Table 3)., exclusiveMinimum: 0, maximum: 10}
      pitch_inertia_kg_m2: {type: number, description: Pitch moment of inertia about the CoG in kg m^2 (paper Table 3)., exclusiveMinimum: 0, maximum: 1.0e+6}
properties:
  raw_data:
    type: string
    description: Folder holding one sub-folder per supplier, each with a supplier.yaml.
    default: raw_data
  truck_data:
    type: string
    description: >-
      Folder holding the truck's measured test-track rides (truck.yaml and the ride exports, docs/truck.md),
      relative to the study's folder as raw_data is. Without that folder the configured vehicle is used and
      the report says the truck is not calibrated.
    default: truck
  strict:
    type: boolean
    description: Fail the run on any rejected file or manifest instead of quarantining it.
    default: false
  max_file_mb:
    type: number
    description: Exports larger than this (MiB) are refused before they are read.
    default: 64
    exclusiveMinimum: 0
    maximum: 4096
  max_test_age_years:
    type: number
    description: A supplier whose drop test (manifest test_date, UFF dataset 151 date) is older than this many years on the report's date is flagged.
    default: 3
    exclusiveMinimum: 0
    maximum: 50
  protocol:
    type: object
    description: The drop-test protocol and the plausibility checks applied to every fit.
    additionalProperties: false
    default: {}
    properties:
      drop_height_m: {type: number, description: Protocol drop height in m (paper 0.25)., default: 0.25, exclusiveMinimum: 0, maximum: 2}
      drop_height_tolerance_m: {type: number, description: Departure from the protocol height that is flagged (m)., default: 0.05, minimum: 0, maximum: 2}
      mass_tolerance_rel: {type: number, description: Relative departure of the tested mass from the reference wheel mass that is flagged., default: 0.25, minimum: 0, maximum: 10}
      natural_frequency_band_hz: {$ref: "#/$defs/band", description: "Fits whose sqrt(k/m)/2 pi lies outside are refused (Hz).", default: [5.0, 200.0]}
      sanity_band_hz: {$ref: "#/$defs/band", description: "Fits whose natural frequency lies outside are flagged (Hz).", default: [15.0, 60.0]}
      max_ci_rel: {type: number, description: 95 % confidence half-width relative to the value above which a fit is flagged (and the waveform fit is not recommended)., default: 0.10, exclusiveMinimum: 0, maximum: 10}
      max_repeat_spread_rel: {type: number, description: Coefficient of variation of repeat drops above which a tire is flagged., default: 0.10, exclusiveMinimum: 0, maximum: 10}
      max_nrmse: {type: number, description: Waveform-fit normalised r.m.s. error above which a fit is flagged (and the waveform fit is not recommended)., default: 0.15, exclusiveMinimum: 0, maximum: 10}
      max_method_disagreement_rel: {type: number, description: "Relative difference of k or c between the waveform fit and the flight-time restitution above which a drop is flagged (clipping, interference and filtering bias one of them).", default: 0.15, exclusiveMinimum: 0, maximum: 10}
  reference_tires:
    type: object
    description: The paper's Table 1 tires; the report's reference row and the stand-in for an untested position.
    additionalProperties: false
    required: [manufacturer, front, rear]
    properties:
      manufacturer: {type: string, description: Name of the reference row., default: "Reference (paper Table 1)"}
      front: {$ref: "#/$defs/tire", description: Reference front tire.}
      rear: {$ref: "#/$defs/tire", description: Reference rear tire.}
  vehicle:
    type: object
    description: The truck (paper Table 3). Values the paper does not give are explicit here.
    additionalProperties: false
    required: [wheelbase_m, load_cases]
    properties:
      name: {type: string, description: Truck name in the report., default: "TCM 25 counterbalance truck"}
      wheelbase_m: {type: number, description: Front to rear wheel centre in m (not in the paper; 1.354 m follows from the 1.472 s rear delay at 0.92 m/s)., default: 1.354, exclusiveMinimum: 0, maximum: 10}
      seat_behind_front_axle_m: {type: number, description: Driver's seat reference point behind the front wheel centre in m (not in the paper)., default: 0.75, minimum: 0, maximum: 10}
      mount:
        type: object
        description: Body-to-axle stiffness and damping (not in the paper; a forklift has no suspension, so stiff).
        additionalProperties: false
        default: {}
        properties:
          k_front_n_per_m: {type: number, description: Front mount stiffness (N/m)., default: 1.0e+8, exclusiveMinimum: 0, maximum: 1.0e+12}
          k_rear_n_per_m: {type: number, description: Rear mount stiffness (N/m)., default: 1.0e+8, exclusiveMinimum: 0, maximum: 1.0e+12}
          c_front_n_s_per_m: {type: number, description: Front mount damping (N s/m)., default: 2.0e+4, minimum: 0, maximum: 1.0e+9}
          c_rear_n_s_per_m: {type: number, description: Rear mount damping (N s/m)., default: 2.0e+4, minimum: 0, maximum: 1.0e+9}
      seat:
        type: [object, "null"]
        description: >-
          A stated seat, used where no measured ride has a seat-pad channel: a suspension carrying the driver
          (one base-excited degree of freedom). null: the seat is a rigid point of the body, as in the paper.
        default: null
        additionalProperties: false
        required: [natural_frequency_hz, damping_ratio]
        properties:
          natural_frequency_hz: {type: number, description: "Natural frequency of the seat carrying the driver, Hz (a suspension seat: about 1.5-2.5 Hz).", minimum: 0.5, maximum: 10}
          damping_ratio: {type: number, description: "Damping ratio of the seat carrying the driver (a suspension seat: about 0.2-0.5).", minimum: 0.02, maximum: 2}
          source: {type: string, description: "Where the values come from, text for the report, e.g. EN 13490 data sheet.", maxLength: 200}
      load_cases:
        type: object
        description: Load cases by key (the keys become file names).
        minProperties: 1
        propertyNames: {pattern: "^[a-z0-9][a-z0-9_-]*$"}
        additionalProperties: {$ref: "#/$defs/load_case"}
  road:
    type: object
    description: The obstacle track (paper section 3, Eq. 16).
    additionalProperties: false
    default: {}
    properties:
      model: {type: string, enum: [eq16, pulse, rolling], description: "eq16: the paper's Fourier series as printed; pulse: the same pulse train from the geometry below; rolling: the wheel-centre path of each tire rolling over the bars.", default: eq16}
      harmonics: {type: integer, description: Number of Fourier harmonics of the bar train., default: 200, minimum: 1, maximum: 5000}
      bar_height_m: {type: number, description: Flat-bar thickness in m (paper 4.5 mm)., default: 0.0045, exclusiveMinimum: 0, maximum: 0.2}
      bar_width_m: {type: number, description: Flat-bar width in m (paper 25 mm)., default: 0.025, exclusiveMinimum: 0, maximum: 1}
      bar_spacing_m: {type: number, description: Bar pitch in m (Eq. 16 implies 0.7995 m at 0.92 m/s)., default: 0.7995, exclusiveMinimum: 0, maximum: 100}
      speed_m_per_s: {type: number, description: Truck speed in m/s (paper 0.92)., default: 0.92, exclusiveMinimum: 0, maximum: 30}
  analysis:
    type: object
    description: Simulation and evaluation settings.
    additionalProperties: false
    default: {}
    properties:
      duration_s: {type: number, description: Simulated duration in s., default: 20.0, minimum: 1, maximum: 600}
      fs_hz: {type: number, description: Output sample rate in Hz (>= 1 kHz keeps the ISO weighting in tolerance)., default: 2000.0, minimum: 250, maximum: 100000}
      solver: {type: string, enum: [steady_state, from_rest], description: "steady_state: periodic response, frequency domain; from_rest: exact discretisation from rest.", default: steady_state}
      comfort_band_hz: {$ref: "#/$defs/band", description: "Band whose r.m.s. is reported (paper: 2.5-5.5 Hz, neck and lumbar resonances).", default: [2.5, 5.5]}
      peak_band_hz: {$ref: "#/$defs/band", description: "Band of the paper's spectral peak (4-5 Hz).", default: [4.0, 5.0]}
      daily_exposure_h: {type: number, description: Daily driving time for A(8) in hours., default: 8.0, exclusiveMinimum: 0, maximum: 24}
      rigid_mount: {type: boolean, description: "Use the rigid-mount limit (body bolted to the axles) instead of the mount stiffness and damping of vehicle.mount.", default: false}
  parametric:
    type: object
    description: Parametric study (paper Figs 12-13) and the k x c comfort map.
    additionalProperties: false
    default: {}
    properties:
      stiffness_factors: {type: array, items: {type: number, exclusiveMinimum: 0, maximum: 100}, minItems: 1, maxItems: 12, description: Factors on the reference tire stiffness (front and rear together)., default: [0.5, 1.0, 1.5]}
      damping_factors: {type: array, items: {type: number, exclusiveMinimum: 0, maximum: 100}, minItems: 1, maxItems: 12, description: Factors on the reference tire damping., default: [0.5, 1.0, 1.5]}
      map_points: {type: integer, description: Grid points per axis of the k x c comfort map., default: 60, minimum: 2, maximum: 400}
      map_k_range_n_per_m: {$ref: "#/$defs/band", description: Front tire stiffness range of the map (N/m); the rear is scaled in proportion., default: [0.5e+6, 4.0e+6]}
      map_c_range_n_s_per_m: {$ref: "#/$defs/band", description: Front tire damping range of the map (N s/m); the rear is scaled in proportion., default: [0.5e+3, 4.0e+3]}
  ranking:
    type: object
    description: "The ranking model (beyond the paper): tires that can only push, a finite test track driven from rest over a range of speeds, and the tire uncertainty carried by a seeded Monte Carlo to the rank."
    additionalProperties: false
    default: {}
    properties:
      track:
        type: object
        description: The finite obstacle test track (in the manner of EN 13059; its dimensions are not public, so they are stated here).
        additionalProperties: false
        default: {}
        properties:
          bars: {type: integer, description: Number of flat bars on the track., default: 8, minimum: 1, maximum: 100}
          first_bar_m: {type: number, description: Flat run-in from the front wheel's start to the first bar's leading edge (m)., default: 1.0, exclusiveMinimum: 0, maximum: 100}
          spacing_m: {type: number, description: Bar pitch (m; the paper's Eq. 16 implies 0.7995 m)., default: 0.7995, exclusiveMinimum: 0, maximum: 100}
          bar_height_m: {type: number, description: Bar thickness (m; paper 4.5 mm)., default: 0.0045, exclusiveMinimum: 0, maximum: 0.2}
          bar_width_m: {type: number, description: Bar length along the track (m; paper 25 mm)., default: 0.025, exclusiveMinimum: 0, maximum: 1}
          spacing_jitter_rel: {type: number, description: "Standard deviation of each gap between bars relative to the pitch, a new track per Monte Carlo draw (seeded; 0: the exact pitch).", default: 0.0, minimum: 0, exclusiveMaximum: 0.5}
          run_out_s: {type: number, description: Settling time evaluated after the rear wheel leaves the last bar (s)., default: 3.0, exclusiveMinimum: 0, maximum: 60}
          geometry: {type: string, enum: [rolling, point], description: "rolling: the wheel-centre path of a rigid wheel of the tire's radius rolling over the bar (the tire envelops a bar far shorter than its contact patch); point: the bar's rectangular profile at one point, as Eq. 16.", default: rolling}
          floor: {type: string, enum: [none, iso8608_a, iso8608_b], description: "none: a level floor between the bars; iso8608_a / iso8608_b: a seeded ISO 8608 random floor of class A or B under the bars, a new floor per draw (a sensitivity case: industrial floors are smoother).", default: none}
      speeds_m_per_s:
        type: array
        items: {type: number, exclusiveMinimum: 0, maximum: 30}
        minItems: 1
        maxItems: 101
        description: Truck speeds evaluated (m/s); the ranking uses the median over speeds and load cases.
        default: [0.70, 0.75, 0.80, 0.85, 0.92, 0.95, 1.00, 1.05, 1.10, 1.15, 1.20]
      fs_hz: {type: number, description: "Sample rate of the ranking simulations (Hz; >= 1 kHz keeps the ISO weighting in tolerance; the contact solver is exact for the sampled floor at any rate).", default: 1000.0, minimum: 1000, maximum: 20000}
      draws: {type: integer, description: Monte Carlo draws of the four tire parameters per supplier., default: 200, minimum: 2, maximum: 20000}
      seed: {type: integer, description: Seed of the Monte Carlo (each supplier draws from its own stream derived from it and its id)., default: 2631, minimum: 0}
      tie_probability: {type: number, description: "Two suppliers are told apart when one is better in at least this share of the paired draws; no tie group holds two that are (docs/method.md).", default: 0.8, exclusiveMinimum: 0.5, exclusiveMaximum: 1}
      map_points: {type: integer, description: Grid points per axis of the k x c map on the ranking model (median over speeds and load cases)., default: 12, minimum: 2, maximum: 60}
      uncertainty:
        type: object
        description: "Parts of each tire's standard uncertainty that the exports cannot give (relative); docs/method.md's formula combines them with the fit interval, the repeat spread and the method disagreement."
        additionalProperties: false
        default: {}
        properties:
          transfer_k_rel: {type: number, description: "Carrying the drop test's k to the truck (a 30-60 kg wheel at impact against a 1-3 t axle load).", default: 0.03, minimum: 0, maximum: 1}
          transfer_c_rel: {type: number, description: "Carrying the drop test's c to the truck (rubber damping depends on frequency and amplitude; the drop test sees the wheel-hop frequency, the ride the body modes).", default: 0.10, minimum: 0, maximum: 1}
          single_drop_repeat_k_rel: {type: number, description: Repeat spread of k assumed where only one drop was delivered., default: 0.02, minimum: 0, maximum: 1}
          single_drop_repeat_c_rel: {type: number, description: Repeat spread of c assumed where only one drop was delivered., default: 0.05, minimum: 0, maximum: 1}
          reference_k_rel: {type: number, description: Uncertainty of the paper's Table 1 k (reference row and stand-in tires)., default: 0.05, minimum: 0, maximum: 1}
          reference_c_rel: {type: number, description: Uncertainty of the paper's Table 1 c (reference row and stand-in tires)., default: 0.15, minimum: 0, maximum: 1}
  report:
    type: object
    description: Report options.
    additionalProperties: false
    default: {}
    properties:
      title: {type: string, description: Report title., default: "Solid tire ride comfort comparison"}
      organisation: {type: string, description: Issuing organisation on the cover., default: ""}
      prepared_by: {type: string, description: Name of the engineer signing the report., default: ""}
required: [reference_tires, vehicle]
