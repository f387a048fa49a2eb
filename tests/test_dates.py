"""Report date and test dates (forkride.pipeline.dates) against calendar facts."""

import datetime as dt

import pytest

from forkride.pipeline import dates


def test_report_epoch_is_the_run_unless_source_date_epoch_fixes_it():
    before = int(dt.datetime.now(dt.UTC).timestamp())
    epoch, source = dates.report_epoch(None, environ={})
    assert source == dates.DATE_FROM_RUN and before - 1 <= epoch <= before + 5
    assert dates.report_epoch(None, environ={"SOURCE_DATE_EPOCH": "1765584000"}) == (1765584000,
                                                                                   dates.DATE_FROM_EPOCH)
    assert dates.report_epoch("", environ={"SOURCE_DATE_EPOCH": ""})[1] == dates.DATE_FROM_RUN
    assert dates.report_epoch(1767225600, environ={"SOURCE_DATE_EPOCH": "5"})[0] == 1767225600
    with pytest.raises(ValueError, match="SOURCE_DATE_EPOCH"):
        dates.report_epoch(None, environ={"SOURCE_DATE_EPOCH": "yesterday"})


@pytest.mark.parametrize("text, expected", [
    ("12-Mar-24 09:14:03", dt.date(2024, 3, 12)),   # LMS Test.Lab / pyuff: %d-%b-%y
    ("12-MAR-24  09:14:03", dt.date(2024, 3, 12)),  # I-DEAS upper case
    ("05-Nov-2025 14:00:00", dt.date(2025, 11, 5)),
    ("2025-11-05 14:00:00", dt.date(2025, 11, 5)),
    ("05.11.2025", dt.date(2025, 11, 5)),
    ("", None), ("NONE", None), ("31-Feb-24", None),
])
def test_uff_dataset_151_dates(text, expected):
    assert dates.parse_uff_date(text) == expected


def test_iso_dates():
    assert dates.parse_iso_date("2025-03-14") == dt.date(2025, 3, 14)
    assert dates.parse_iso_date("2025-03-14T09:30:00+01:00") == dt.date(2025, 3, 14)
    assert dates.parse_iso_date(dt.date(2025, 3, 14)) == dt.date(2025, 3, 14)
    for bad in ("14.03.2025", "2025-02-30", "March 2025", "2025-3-14"):
        with pytest.raises(ValueError, match="ISO 8601"):
            dates.parse_iso_date(bad)


def test_age_in_years():
    # 2026-01-01 00:00 UTC; 2023-01-01 is 1096 days earlier (2024 a leap year)
    assert dates.age_years(dt.date(2023, 1, 1), 1767225600) == pytest.approx(1096 / 365.2425)
    assert dates.age_years(dt.date(2026, 1, 2), 1767225600) < 0
