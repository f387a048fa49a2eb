"""The truck stage: calibration of the half-car and its seat on measured test-track rides."""
