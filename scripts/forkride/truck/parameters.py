"""The truck calibration's parameters: their names in ``calibration.json`` (the SI unit in the name), the
half-car's fields they set, their units, and the seat mass's start and bounds."""

from __future__ import annotations

from forkride.ride.seat import PARAMETERS as _SEAT_PARAMETERS

MOUNT_NAMES = ("mount_k_front_n_per_m", "mount_k_rear_n_per_m", "mount_c_front_n_s_per_m",
               "mount_c_rear_n_s_per_m")
MOUNT_FIELDS = ("k_bf", "k_br", "c_bf", "c_br")
#: The seat's suspended mass (the seat top and the driver's share on it), kg: its start and, where the
#: rides do not identify it, its value. Its load on the body moves the body's lightly damped modes.
SEAT_MASS_KG = 75.0
SEAT_MASS_BOUNDS = (5.0, 300.0)
FIELD_NAMES = {**dict(zip(MOUNT_FIELDS, MOUNT_NAMES)), "seat_mass_kg": "seat_suspended_mass_kg"}
CONFIG_FIELDS = ("k_front_n_per_m", "k_rear_n_per_m", "c_front_n_s_per_m", "c_rear_n_s_per_m")
#: The seat's parameters in calibration.json: ``seat_`` and the name of :data:`forkride.ride.seat.PARAMETERS`
#: (the first two for a single suspension, all five for a seat of two stages).
SEAT_NAMES = tuple(f"seat_{n}" for n in _SEAT_PARAMETERS)
UNITS = {"seat_suspended_mass_kg": "kg", "mount_k_front_n_per_m": "N/m", "mount_k_rear_n_per_m": "N/m", "mount_c_front_n_s_per_m": "N s/m",
         "mount_c_rear_n_s_per_m": "N s/m", "seat_natural_frequency_hz": "Hz", "seat_damping_ratio": "1",
         "seat_cushion_frequency_hz": "Hz", "seat_cushion_damping_ratio": "1", "seat_driver_mass_fraction": "1"}
