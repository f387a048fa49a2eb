"""The contracts the stages exchange: ids, names and the record every reader returns.

Every constant here has this one home; the modules and the workflow import it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

#: The paper's Table 1 tires as a pseudo-supplier: the reference row of every comparison (never ranked).
REFERENCE = "_reference"
#: Tire positions on the truck.
POSITIONS = ("front", "rear")
#: Identification methods, most preferred first (recommendation and vote ties follow this order).
METHODS = ("waveform", "impacts", "paper")
#: Standard acceleration of gravity, m/s^2 (CGPM 1901, exact; the value of ``scipy.constants.g``).
STANDARD_GRAVITY = 9.80665
#: Factor to m/s^2 of each acceleration unit an export may state (readers, writers, synthesisers).
UNIT_SCALE = {"m/s^2": 1.0, "g": STANDARD_GRAVITY, "mm/s^2": 1e-3}


@dataclass(frozen=True)
class AccelerationRecord:
    """One accelerometer channel as measured, in SI units.

    Attributes
    ----------
    t : ndarray
        Time in s, strictly increasing, uniformly sampled.
    a : ndarray
        Acceleration in m/s^2 as measured (specific force, AC-coupled if the sensor is).
    fs : float
        Sample rate in Hz.
    source : str
        Path of the file the record came from.
    fmt : str
        Format detected: ``"delimited"``, ``"pulse"``, ``"uff58"``, ``"uff58b"`` or ``"synthetic"``.
    channel : str
        Name of the channel read, as written in the file (column name, PULSE ``Channel``, UFF
        dataset 58 ID line), empty if the file names none.
    unit_in_file : str
        The unit found in (or given for) the file, e.g. ``"g"``.
    scale_to_si : float
        Factor applied to the file's values to get m/s^2 (1.0 when none was needed).
    meta : dict
        Other header information (str -> str), kept for provenance; UFF records list the dataset
        numbers skipped (``skipped_datasets``) and dataset 151's ``uff_program`` and ``uff_date``.
    channels : tuple of str
        All channels the file holds, in file order (1-based numbers count in this order).
    """

    t: np.ndarray
    a: np.ndarray
    fs: float
    source: str = ""
    fmt: str = ""
    channel: str = ""
    unit_in_file: str = "m/s^2"
    scale_to_si: float = 1.0
    meta: dict = field(default_factory=dict)
    channels: tuple = ()

    @property
    def duration(self) -> float:
        """Record length in s."""
        return float(self.t[-1] - self.t[0]) if len(self.t) else 0.0
