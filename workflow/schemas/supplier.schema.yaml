$schema: "https://json-schema.org/draft/2020-12/schema"
title: supplier.yaml
description: >
  One supplier's drop-test submission: raw_data/<supplier-id>/supplier.yaml. File names are relative
  to the supplier's folder and may not leave it, and may not hold control, bidirectional or zero-width
  characters. Every number must be finite: NaN and infinities (.nan, .inf) are refused by the loader,
  since JSON Schema bounds let NaN through. Names may not be blank (white space or invisible only).
type: object
additionalProperties: false
required: [manufacturer, positions]
properties:
  manufacturer:
    type: string
    description: Tire manufacturer's name as it should appear in the report.
    minLength: 1
    maxLength: 120
  contact:
    type: string
    description: Optional contact at the supplier (free text, shown escaped).
    maxLength: 200
    default: ""
  notes:
    type: string
    description: Optional notes from the supplier (free text, shown escaped).
    maxLength: 2000
    default: ""
  test_date:
    type: string
    description: >
      Optional date of the drop tests, ISO 8601 (2025-03-14; a time may follow, 2025-03-14T09:30). The
      report shows it with the supplier and flags a test older than max_test_age_years of config.yaml.
    minLength: 10
    maxLength: 40
  positions:
    type: object
    description: Tested tires by axle position; at least one of front, rear.
    additionalProperties: false
    minProperties: 1
    properties:
      front: {$ref: "#/$defs/position"}
      rear: {$ref: "#/$defs/position"}
$defs:
  position:
    type: object
    additionalProperties: false
    required: [model, size, mass_kg, drop_height_m, files]
    properties:
      model:
        type: string
        description: Tire model (trade name).
        minLength: 1
        maxLength: 120
      size:
        type: string
        description: Tire size designation, e.g. 7.00-12.
        minLength: 1
        maxLength: 40
      diameter_m:
        type: number
        description: Outer diameter of the tire in m (used by the rolling-wheel road model).
        exclusiveMinimum: 0.1
        maximum: 2.0
        default: 0.6
      mass_kg:
        type: number
        description: Dropped mass including wheel and fixture, kg.
        exclusiveMinimum: 0
        maximum: 1000
      drop_height_m:
        type: number
        description: Drop height, lowest point of the tire to the ground, m.
        exclusiveMinimum: 0
        maximum: 2.0
      fs_hz:
        type: number
        description: Sample rate for exports that carry neither a time column nor a rate (Hz).
        minimum: 100
        maximum: 1000000
      units:
        type: string
        description: Acceleration unit for exports whose header does not say.
        enum: ["m/s^2", "g", "mm/s^2"]
      channel:
        description: >
          Channel to read from exports holding several (a UFF with several dataset 58 records, a
          delimited file with several acceleration columns, a PULSE export with several signals):
          its name as written in the file, or its 1-based number. Needed when a file holds more
          than one acceleration channel; such a file is refused without it.
        oneOf:
          - {type: string, minLength: 1, maxLength: 120}
          - {type: integer, minimum: 1, maximum: 1000}
      files:
        type: array
        description: >-
          Export files of the drops of this tire (relative to the supplier folder): a file name, or
          {file, drop_height_m} for a drop from another height than the position's drop_height_m
          (all drops of a tire are fitted together; two heights widen the deflections seen).
        minItems: 1
        maxItems: 50
        items:
          oneOf:
            - type: string
              minLength: 1
              maxLength: 200
            - type: object
              additionalProperties: false
              required: [file]
              properties:
                file: {type: string, minLength: 1, maxLength: 200}
                drop_height_m: {type: number, exclusiveMinimum: 0, maximum: 2.0}
