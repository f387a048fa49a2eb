"""The verdict on one drop record: the one function ``forkride fit`` and the pipeline's fit stage take.

A record is **rejected** when it cannot be read or is not a drop of this wheel as stated (the
readers, and :func:`forkride.identify.identify_record` with its physics checks,
:mod:`forkride.identify.drop_checks`); **flagged** when a tire is identified from it with a warning
(its signal checks, :mod:`forkride.identify.plausibility`; a release not in the record; a tire left
to the paper's Eq. 5-7 alone; a waveform fit whose NRMSE or confidence interval is above the
protocol's limits); **accepted** otherwise. The tire's own checks across its drops (natural-frequency
sanity band, protocol height and mass, repeat spread, method disagreement, contact law) are
:func:`forkride.pipeline.quality.fit_flags`'.
"""

from __future__ import annotations

from forkride.errors import InputError
from forkride.textsafe import console_safe

__all__ = ["STATUSES", "judge_file", "judge_record", "record_flags"]

#: A record's verdicts, worst last.
STATUSES = ("accepted", "flagged", "rejected")


def record_flags(result: dict, protocol) -> list[dict]:
    """Flags ``{"code", "message"}`` of one identified record (``identify_record``'s ``result``).

    Its signal and drop flags, and the waveform fit's confidence intervals and NRMSE against
    ``protocol.max_ci_rel`` and ``protocol.max_nrmse``.
    """
    from forkride.study import Protocol

    protocol = Protocol.coerce(protocol)
    flags = []
    wf = result["methods"].get("waveform") or {}
    for key, label in (("k", "stiffness"), ("c", "damping")):
        ci, val = wf.get(f"{key}_ci95"), wf.get(key)
        if ci and val and all(x is not None for x in ci):
            half = 0.5 * (ci[1] - ci[0]) / abs(val)
            if half > protocol.max_ci_rel:
                flags.append({"code": "wide_ci", "message": f"95 % confidence interval of {label} is "
                                                            f"+/-{half:.1%}, above {protocol.max_ci_rel:.0%}"})
    nrmse = wf.get("nrmse")
    if nrmse is not None and nrmse > protocol.max_nrmse:
        flags.append({"code": "poor_fit", "message": f"waveform fit NRMSE {nrmse:.3f} above {protocol.max_nrmse:g}"})
    return [{"code": f["code"], "message": f["message"]} for f in result.get("signal_flags") or []] + flags


def judge_record(record, mass_kg: float, drop_height_m: float, protocol) -> dict:
    """The verdict on one drop record (module docstring).

    Parameters
    ----------
    record : AccelerationRecord
        The record as read.
    mass_kg, drop_height_m : float
        Stated dropped mass (kg) and drop height (m) of this drop.
    protocol : forkride.study.Protocol (or its config.yaml mapping)
        The study's ``protocol``: the identification's limits and the drop-height tolerance.

    Returns
    -------
    dict
        ``status`` (one of :data:`STATUSES`), ``reason`` (why it was rejected: one console-safe line,
        ``file: field: reason``; empty otherwise), ``flags`` (:func:`record_flags`) and ``result``
        (:func:`forkride.identify.identify_record`'s, None if rejected).
    """
    from forkride.identify.fit import identify_record
    from forkride.study import Protocol

    protocol = Protocol.coerce(protocol)
    try:
        result = identify_record(record, mass_kg=mass_kg, drop_height_m=drop_height_m,
                                 natural_frequency_band_hz=protocol.natural_frequency_band_hz,
                                 max_nrmse=protocol.max_nrmse, max_ci_rel=protocol.max_ci_rel,
                                 drop_height_tolerance_m=protocol.drop_height_tolerance_m)
    except InputError as exc:  # reasons may quote file content: console-safe everywhere
        return {"status": "rejected", "reason": console_safe(exc), "flags": [], "result": None}
    flags = record_flags(result, protocol)
    return {"status": "flagged" if flags else "accepted", "reason": "", "flags": flags, "result": result}


def judge_file(path, mass_kg: float, drop_height_m: float, protocol, *, fs_hz=None, units=None, channel=None,
               max_bytes=None) -> tuple[object, dict]:
    """Read one export (:func:`forkride.exports.readers.read`) and judge it (:func:`judge_record`).

    Returns ``(record, verdict)``; ``record`` is None where the reader refused the file (the
    verdict is then ``rejected`` with the reader's reason).
    """
    from forkride.exports import readers

    kw = {} if max_bytes is None else {"max_bytes": max_bytes}
    try:
        rec = readers.read(path, fs_hz=fs_hz, units=units, channel=channel, **kw)
    except InputError as exc:
        return None, {"status": "rejected", "reason": console_safe(exc), "flags": [], "result": None}
    return rec, judge_record(rec, mass_kg, drop_height_m, protocol)
