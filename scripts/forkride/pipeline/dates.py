"""Dates a signed report carries: the report's own, and how old each supplier's test is.

The report is dated by the run (the reproducible-builds convention): the day it is made, unless
``SOURCE_DATE_EPOCH`` is set, which fixes it (tests and byte-identical re-renders set it). A
supplier's test date comes from its manifest (``test_date``, ISO 8601) and from the exports that
carry one (UFF dataset 151, in the writer's ``DD-Mon-YY`` form).
"""

from __future__ import annotations

import datetime as dt
import os
import re
import time

__all__ = ["report_epoch", "parse_iso_date", "parse_uff_date", "test_dates", "age_years"]

#: Where the report's date came from, as the provenance section words it.
DATE_FROM_EPOCH = "SOURCE_DATE_EPOCH"
DATE_FROM_RUN = "date of the run"
_DAYS_PER_YEAR = 365.2425


def report_epoch(value=None, environ=None) -> tuple[int, str]:
    """The report's date in seconds since 1970 (UTC) and where it came from.

    Parameters
    ----------
    value : int or str, optional
        A date fixed by the caller (a ``SOURCE_DATE_EPOCH`` recorded by the run); ``""`` or None: not
        given.
    environ : mapping, optional
        The environment (default ``os.environ``), read for ``SOURCE_DATE_EPOCH``.

    Returns
    -------
    epoch : int
    source : str
        :data:`DATE_FROM_EPOCH` when ``value`` or ``SOURCE_DATE_EPOCH`` fixed it, else
        :data:`DATE_FROM_RUN`.

    Raises
    ------
    ValueError
        ``SOURCE_DATE_EPOCH`` (or ``value``) is not a whole non-negative number of seconds.
    """
    env = os.environ if environ is None else environ
    for given in (value, env.get("SOURCE_DATE_EPOCH")):
        if given is None or str(given).strip() == "":
            continue
        text = str(given).strip()
        if not re.fullmatch(r"[0-9]{1,12}", text):
            raise ValueError(f"SOURCE_DATE_EPOCH: {text[:40]!r} is not a whole number of seconds since 1970")
        return int(text), DATE_FROM_EPOCH
    return int(time.time()), DATE_FROM_RUN


def parse_iso_date(value) -> dt.date:
    """A date from ISO 8601 text (``2025-03-14``, ``2025-03-14T09:30:00+01:00``) or a YAML date.

    Raises
    ------
    ValueError
        Not an ISO 8601 calendar date (the message says what was found).
    """
    if isinstance(value, dt.datetime):
        return value.date()
    if isinstance(value, dt.date):
        return value
    text = str(value).strip()
    if not re.fullmatch(r"[0-9]{4}-[0-9]{2}-[0-9]{2}([T ].*)?", text):
        raise ValueError(f"{text[:40]!r} is not an ISO 8601 date (YYYY-MM-DD)")
    try:
        return dt.datetime.fromisoformat(text).date() if len(text) > 10 else dt.date.fromisoformat(text)
    except ValueError:
        raise ValueError(f"{text[:40]!r} is not a valid ISO 8601 date (YYYY-MM-DD)") from None


#: Date forms of UFF dataset 151 as measurement software writes them (I-DEAS and LMS ``DD-Mon-YY``).
_UFF_FORMS = ("%d-%b-%y", "%d-%b-%Y", "%Y-%m-%d", "%d.%m.%Y", "%d.%m.%y")


def parse_uff_date(text: str) -> dt.date | None:
    """The calendar date of a UFF dataset 151 date field (``12-Mar-24 09:14:03``), or None."""
    first = str(text or "").split()
    if not first:
        return None
    for form in _UFF_FORMS:
        try:
            return dt.datetime.strptime(first[0].title() if "%b" in form else first[0], form).date()
        except ValueError:
            continue
    return None


def age_years(date: dt.date, as_of_epoch: int) -> float:
    """Years from ``date`` to the UTC day of ``as_of_epoch`` (negative: a date after it)."""
    as_of = dt.datetime.fromtimestamp(as_of_epoch, dt.UTC).date()
    return (as_of - date).days / _DAYS_PER_YEAR


def test_dates(manifest: dict, fits: list[dict]) -> list[dict]:
    """A supplier's test dates: the manifest's ``test_date`` and every accepted export's own.

    Parameters
    ----------
    manifest : dict
        The ``results/manifests/<supplier>.json`` record.
    fits : list of dict
        The supplier's ``results/fits/<supplier>/<position>.json`` records.

    Returns
    -------
    list of dict
        ``{"date": "YYYY-MM-DD", "source": ..., "item": ...}``, the manifest's first, then the exports'
        in file order; ``source`` is ``"manifest test_date"`` or ``"UFF dataset 151"``.
    """
    out = []
    if manifest.get("test_date"):
        out.append({"date": manifest["test_date"], "source": "manifest test_date",
                    "item": manifest.get("manifest_path", "")})
    for fit in fits:
        for drop in fit.get("drops") or []:
            if drop.get("status") != "accepted":
                continue
            date = parse_uff_date((drop.get("reader_meta") or {}).get("uff_date", ""))
            if date is not None:
                out.append({"date": date.isoformat(), "source": "UFF dataset 151", "item": drop.get("path", "")})
    return out
