"""Checks and conversions shared by the export readers: units, sample rate, values, the record."""

from __future__ import annotations

import numpy as np

from forkride.identify.bounce import UNIT_SCALE
from forkride.errors import InputError
from forkride.contracts import AccelerationRecord

#: Plausible sample rates of a drop-test export, Hz: outside, the header or the time column is wrong.
FS_RANGE_HZ = (100.0, 1.0e6)
#: Largest record accepted, samples (about 13 min at 131 kHz).
MAX_SAMPLES = 100_000_000
#: Fewest samples that can hold a drop test at all.
MIN_SAMPLES = 16
#: Relative distance within which a sample rate is snapped to the nearest whole Hz: UFF stores the
#: abscissa increment with 6 significant digits (1/51200 s reads back as 51199.87 Hz), a 5e-6 error.
FS_SNAP_REL = 1e-5
#: How many bytes of a text file are inspected to find the format and the header.
_HEAD_BYTES = 65536

_UNIT_ALIASES = {
    "m/s^2": "m/s^2", "m/s2": "m/s^2", "m/s²": "m/s^2", "m/s**2": "m/s^2", "ms^-2": "m/s^2",
    "ms-2": "m/s^2", "m s^-2": "m/s^2", "m*s^-2": "m/s^2", "m/s/s": "m/s^2", "m/sec^2": "m/s^2",
    "g": "g", "gn": "g", "g0": "g", "g_n": "g",
    "mm/s^2": "mm/s^2", "mm/s2": "mm/s^2", "mm/s²": "mm/s^2", "mm/s**2": "mm/s^2", "mms^-2": "mm/s^2",
}


def canonical_unit(source, text: str) -> str:
    """The unit key of :data:`forkride.identify.bounce.UNIT_SCALE` for a unit as spelt in a file."""
    key = " ".join(text.strip().strip("[]()").split()).lower()
    if key in _UNIT_ALIASES:
        return _UNIT_ALIASES[key]
    if key.replace(" ", "") in _UNIT_ALIASES:
        return _UNIT_ALIASES[key.replace(" ", "")]
    raise InputError(source, "units", f"unknown acceleration unit {text.strip()!r} "
                     f"(known: {', '.join(sorted(UNIT_SCALE))})")


def snap_sample_rate(fs_hz: float) -> float:
    """Round a sample rate to the nearest whole Hz if within :data:`FS_SNAP_REL` of it."""
    nearest = round(fs_hz)
    if nearest > 0 and abs(fs_hz - nearest) <= FS_SNAP_REL * nearest:
        return float(nearest)
    return float(fs_hz)


def _check_fs(source, fs_hz, where):
    if not np.isfinite(fs_hz) or not FS_RANGE_HZ[0] <= fs_hz <= FS_RANGE_HZ[1]:
        raise InputError(source, "sample rate", f"{fs_hz:.6g} Hz from {where} is outside "
                         f"{FS_RANGE_HZ[0]:g} Hz - {FS_RANGE_HZ[1]:g} Hz")


def _check_values(source, a, field="acceleration"):
    if len(a) < MIN_SAMPLES:
        raise InputError(source, field, f"only {len(a)} samples; a drop test needs at least {MIN_SAMPLES}")
    bad = ~np.isfinite(a)
    if np.any(bad):
        raise InputError(source, field, f"NaN or infinite value at data row {int(np.argmax(bad)) + 1}")


def _fs_from_time(source, t):
    """Sample rate from a time column, after checking it is increasing and uniform."""
    if not np.all(np.isfinite(t)):
        raise InputError(source, "time", f"NaN or infinite time at data row {int(np.argmax(~np.isfinite(t))) + 1}")
    d = np.diff(t)
    if np.any(d <= 0):
        i = int(np.argmax(d <= 0)) + 2
        what = "duplicated" if d[i - 2] == 0 else "decreasing"
        raise InputError(source, "time", f"non-monotonic time: {what} at data row {i}")
    dt = (t[-1] - t[0]) / (len(t) - 1)
    # Rows carry rounded times; a gap or a changing rate shows as steps far from the mean step or
    # times drifting from the uniform grid by a sizeable part of a step.
    drift = np.max(np.abs(t - (t[0] + dt * np.arange(len(t)))))
    if np.max(np.abs(d - dt)) > 0.5 * dt or drift > 0.25 * dt:
        raise InputError(source, "time", "non-uniform sampling: time steps vary "
                         f"from {d.min():.6g} s to {d.max():.6g} s")
    return snap_sample_rate(1.0 / dt)


def _make_record(source, fmt, t0, a_file, fs, unit, channel, meta):
    _check_fs(source, fs, "the file")
    scale = UNIT_SCALE[unit]
    a = np.asarray(a_file, dtype=float) * scale
    t = float(t0) + np.arange(len(a)) / fs
    return AccelerationRecord(t=t, a=a, fs=float(fs), source=str(source), fmt=fmt, channel=channel,
                              unit_in_file=unit, scale_to_si=scale, meta=meta)


def _resolve_unit(source, in_file, given):
    if in_file and given and canonical_unit(source, in_file) != given:
        raise InputError(source, "units", f"the file says {in_file!r} but {given!r} was given")
    if in_file:
        return canonical_unit(source, in_file)
    if given:
        if given not in UNIT_SCALE:
            raise InputError(source, "units", f"unknown unit {given!r}")
        return given
    raise InputError(source, "units", "the file does not state the acceleration unit; "
                     "give it (--units m/s^2, g or mm/s^2)")
