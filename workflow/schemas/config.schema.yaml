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
      damping_factors: {type: array, items: {type: number, minimum: 0, maximum: 100}, minItems: 1, maxItems: 12, description: Factors on the reference tire damping., default: [0.5, 1.0, 1.5]}
      map_points: {type: integer, description: Grid points per axis of the k x c comfort map., default: 60, minimum: 2, maximum: 400}
      map_k_range_n_per_m: {$ref: "#/$defs/band", description: Front tire stiffness range of the map (N/m); the rear is scaled in proportion., default: [0.5e+6, 4.0e+6]}
      map_c_range_n_s_per_m: {$ref: "#/$defs/band", description: Front tire damping range of the map (N s/m); the rear is scaled in proportion., default: [0.5e+3, 4.0e+3]}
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
