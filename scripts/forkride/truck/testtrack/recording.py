"""What the accelerometers on a running truck record of the test-track truth, and the truck folder written
from the records (:func:`write_truck_folder`, docs/truck.md).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import scipy.signal

#: Channel names of the rides a truck folder holds (as the contract's example spells them).
CHANNEL_NAMES = {"seat_base": "floor Z", "seat_pad": "seat pad Z"}
#: Export formats :func:`write_truck_folder` writes, and each one's file extension.
FORMATS = {"csv": "csv", "csv-eu": "csv", "tsv-rate": "txt", "pulse": "txt", "uff58": "uff", "uff58b": "uff"}


def sensor_chain(acc, fs_hz: float, rng: np.random.Generator, *, ac_corner_hz: float | None = 0.5,
                 noise_rms_m_s2: float = 0.02, engine_hz: float = 27.0, engine_amp_m_s2: float = 0.3,
                 engine_harmonics=(1.0, 0.4), engine_phase_rad=None) -> np.ndarray:
    """What an accelerometer on a running truck records of the true acceleration ``acc``.

    The engine's tone and its harmonics (harmonic ``j`` at ``j engine_hz``, amplitude
    ``engine_amp_m_s2 * engine_harmonics[j - 1]``) and white noise of ``noise_rms_m_s2`` are added, then
    the sensor's first-order AC coupling (a 1st-order Butterworth high-pass at ``ac_corner_hz``,
    ``scipy.signal.butter`` / ``sosfilt``; None: DC coupled) acts on the sum. The engine ran and the
    sensor was on before the record started: the chain runs over a lead-in of ten time constants of the
    coupling on the truck at rest, which is then cut, so the record holds no switch-on transient.

    Parameters
    ----------
    acc : array_like, shape (nt,)
        True acceleration, m/s^2, at ``fs_hz``.
    fs_hz : float
    rng : numpy.random.Generator
        Draws the engine's phases (unless given), then the noise.
    engine_phase_rad : sequence of float, optional
        The harmonics' phases at the record's start (e.g. a tone passed through a seat, whose phase is
        the seat base's shifted by the seat's transmissibility).

    Returns
    -------
    ndarray, shape (nt,), float
    """
    acc = np.asarray(acc, dtype=float)
    if acc.ndim != 1 or not np.all(np.isfinite(acc)):
        raise ValueError("The parameter 'acc' must be a 1-D array of finite accelerations.")
    if not (math.isfinite(fs_hz) and fs_hz > 0):
        raise ValueError(f"The parameter 'fs_hz' must be a finite number > 0, got {fs_hz!r}.")
    if ac_corner_hz is not None and not (0 < ac_corner_hz < fs_hz / 2):
        raise ValueError(f"The parameter 'ac_corner_hz' must lie in (0, {fs_hz / 2:g}) Hz, got {ac_corner_hz!r}.")
    harm = np.asarray(engine_harmonics, dtype=float)
    if harm.size and (len(harm) * engine_hz >= fs_hz / 2 or not engine_hz > 0):
        raise ValueError(f"The engine's harmonics ({engine_hz!r} Hz x {len(harm)}) must lie below the "
                         f"Nyquist frequency {fs_hz / 2:g} Hz.")
    phase = (rng.uniform(0.0, 2 * np.pi, harm.size) if engine_phase_rad is None
             else np.asarray(engine_phase_rad, dtype=float))
    if phase.shape != harm.shape:
        raise ValueError(f"The parameter 'engine_phase_rad' must give one phase per harmonic ({harm.size}).")
    lead = int(math.ceil(10.0 / (2 * np.pi * ac_corner_hz) * fs_hz)) if ac_corner_hz else 0
    t = (np.arange(acc.size + lead) - lead) / fs_hz
    x = np.concatenate([np.zeros(lead), acc])
    for j, (amp, ph) in enumerate(zip(harm, phase), start=1):
        x += engine_amp_m_s2 * amp * np.sin(2 * np.pi * j * engine_hz * t + ph)
    x += noise_rms_m_s2 * rng.standard_normal(x.size)
    if ac_corner_hz:
        x = scipy.signal.sosfilt(scipy.signal.butter(1, ac_corner_hz, "highpass", fs=fs_hz, output="sos"), x)
    return x[lead:]


def write_truck_folder(root, rides, *, truck_name: str, tires: str, seat_behind_front_axle_m: float | None = None,
                       seat_text: str | None = None, fmt: str = "csv", test_date: str | None = None,
                       digits: int = 6) -> dict:
    """Write a truck folder (``truck.yaml`` and one export per ride) as issue 28's contract lays it out.

    Parameters
    ----------
    root : str or Path
        The folder (created; files of the same names are replaced).
    rides : sequence of mapping
        One per ride: ``file`` (name, with its extension), ``load_case``, ``speed_m_per_s`` (nominal),
        ``fs_hz``, ``seat_base`` (recorded, m/s^2) and optionally ``seat_pad`` (None or absent: no pad
        channel), ``fmt`` (overrides ``fmt``), ``pad_first`` (the pad's channel written first),
        ``by_number`` (truck.yaml names the channels by number), ``units`` (of the file, default m/s^2).
    truck_name, tires, seat_behind_front_axle_m, seat_text, test_date
        truck.yaml's ``truck``, ``tires`` (a raw_data supplier id), ``seat_behind_front_axle_m``, ``seat``
        and ``test_date`` (ISO 8601 text); None leaves an optional key out.
    fmt : str
        One of :data:`FORMATS`: comma-separated with a time column, ``csv-eu`` (semicolons, decimal
        comma), ``tsv-rate`` (tab-separated, the rate in the header), B&K PULSE, UFF 58 ASCII or binary.
    digits : int
        Significant digits of the text formats' values.

    Returns
    -------
    dict
        truck.yaml's content.
    """
    import yaml

    from forkride import exports
    from forkride.contracts import AccelerationRecord

    root = Path(root)
    root.mkdir(parents=True, exist_ok=True)
    entries = []
    for ride in rides:
        kind = ride.get("fmt", fmt)
        if kind not in FORMATS:
            raise ValueError(f"The parameter 'fmt' must be one of {sorted(FORMATS)}, got {kind!r}.")
        fs, units = float(ride["fs_hz"]), ride.get("units", "m/s^2")
        order = [k for k in ("seat_base", "seat_pad") if ride.get(k) is not None]
        if ride.get("pad_first"):
            order.reverse()
        t = np.arange(len(ride["seat_base"])) / fs
        recs = [AccelerationRecord(t=t, a=np.asarray(ride[k], dtype=float), fs=fs, fmt="synthetic",
                                   channel=CHANNEL_NAMES[k]) for k in order]
        path = root / ride["file"]
        title = "Test-track ride"
        if kind in ("csv", "csv-eu", "tsv-rate"):
            delim, dec = {"csv": (",", "."), "csv-eu": (";", ","), "tsv-rate": ("\t", ".")}[kind]
            head = [f"{title} export", f"Sample rate{delim}{f'{fs:.9g}'.replace('.', dec)} Hz"]
            exports.write_delimited(path, recs, delimiter=delim, decimal=dec, units=units, digits=digits,
                                    time_column=kind != "tsv-rate", header_lines=head)
        elif kind == "pulse":
            exports.write_pulse(path, recs, units=units, digits=digits, title=title)
        else:
            exports.write_uff(path, recs, binary=kind == "uff58b", units=units, title=title)
        channels = {k: (order.index(k) + 1 if ride.get("by_number") else CHANNEL_NAMES[k])
                    for k in ("seat_base", "seat_pad") if k in order}
        entries.append({"file": ride["file"], "load_case": ride["load_case"],
                        "speed_m_per_s": float(ride["speed_m_per_s"]), "channels": channels})
    manifest = {"truck": truck_name}
    if test_date is not None:
        manifest["test_date"] = str(test_date)
    manifest["tires"] = tires
    if seat_behind_front_axle_m is not None:
        manifest["seat_behind_front_axle_m"] = float(seat_behind_front_axle_m)
    if seat_text is not None:
        manifest["seat"] = seat_text
    manifest["rides"] = entries
    (root / "truck.yaml").write_text(yaml.safe_dump(manifest, sort_keys=False, allow_unicode=True), encoding="utf-8")
    return manifest
