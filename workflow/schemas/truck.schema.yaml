$schema: "https://json-schema.org/draft/2020-12/schema"
title: truck.yaml
description: >
  The truck as measured: truck/truck.yaml (config key truck_data) and its test-track rides, each an
  export of the seat-base (and seat-pad) accelerometer over the configured ranking track
  (docs/truck.md). File names are relative to the truck folder and may not leave it, and may not hold
  control, bidirectional or zero-width characters. Every number must be finite: NaN and infinities
  (.nan, .inf) are refused by the loader, since JSON Schema bounds let NaN through. Unknown keys are
  refused.
type: object
additionalProperties: false
required: [truck, tires, rides]
properties:
  truck:
    type: string
    description: The truck as it should appear in the report (make, model, serial).
    minLength: 1
    maxLength: 200
  test_date:
    type: string
    description: Optional date of the rides, ISO 8601 (2026-10-20; a time may follow, 2026-10-20T09:30).
    minLength: 10
    maxLength: 40
  tires:
    type: string
    description: >
      The raw_data/ supplier folder whose tires were on the truck during the rides (its id); the
      calibration rides those tires' identified laws, and is refused if that supplier is absent or
      rejected.
    pattern: "^(?=.{1,64}$)[a-z0-9][a-z0-9_-]*$"
  seat_behind_front_axle_m:
    type: number
    description: Optional position of the seat base's accelerometer behind the front wheel centre, measured on the truck, m.
    exclusiveMinimum: 0
    maximum: 10
  seat:
    type: string
    description: Optional description of the seat, text for the report (e.g. "Mechanical suspension seat, driver 78 kg").
    maxLength: 200
  rides:
    type: array
    description: Runs over the configured ranking track (ranking.track of config.yaml), one export each.
    minItems: 1
    maxItems: 50
    items: {$ref: "#/$defs/ride"}
$defs:
  channel:
    description: >
      A channel of the export: its name as written in the file, or its 1-based number (as the channel of
      supplier.yaml).
    oneOf:
      - {type: string, minLength: 1, maxLength: 120}
      - {type: integer, minimum: 1, maximum: 1000}
  ride:
    type: object
    additionalProperties: false
    required: [file, load_case, speed_m_per_s]
    properties:
      file:
        type: string
        description: The ride's export (CSV/TXT, PULSE ASCII, UFF 58/58b), relative to the truck folder.
        minLength: 1
        maxLength: 200
      load_case:
        type: string
        description: The ride's load case, a key of vehicle.load_cases of config.yaml.
        pattern: "^[a-z0-9][a-z0-9_-]*$"
        maxLength: 64
      speed_m_per_s:
        type: number
        description: Nominal speed as the driver held it, m/s (the true speed may differ by a few %).
        exclusiveMinimum: 0
        maximum: 30
      channels:
        type: object
        description: >
          The ride's channels, vertical, up positive. Without channels, the export must hold exactly one
          acceleration channel: the seat base's.
        additionalProperties: false
        required: [seat_base]
        properties:
          seat_base:
            $ref: "#/$defs/channel"
            description: The seat base's accelerometer, on the floor at the seat's mounting.
          seat_pad:
            $ref: "#/$defs/channel"
            description: Optional, the SAE pad's accelerometer, between the driver and the cushion.
      fs_hz:
        type: number
        description: Sample rate for exports that carry neither a time column nor a rate (Hz).
        minimum: 100
        maximum: 1000000
      units:
        type: string
        description: Acceleration unit for exports whose header does not say.
        enum: ["m/s^2", "g", "mm/s^2"]
