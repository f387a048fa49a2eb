"""A record that is not a tire's drop never passes as one (issue 29).

The two records of the issue (a shaker's 30 Hz sine; a trigger 60 ms after the first lift-off) against
a valid drop of the same tire from the same generator; a seeded property test over records that are
not drops (tests/bad_inputs/make_corpus.py, ``not_a_drop``), each through the one verdict function
both ``forkride fit`` and the fit stage take; the physics checks on their analytic limits.
"""

from __future__ import annotations

import dataclasses
import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from forkride.contracts import STANDARD_GRAVITY as G
from forkride.contracts import AccelerationRecord
from forkride.identify import bounce, drop_checks
from forkride.identify.segment import find_impacts
from forkride.identify.verdict import judge_record
from forkride.pipeline.quality import fit_flags, tire_status

TESTS = Path(__file__).resolve().parent
CONFIG = yaml.safe_load((TESTS.parent / "config.yaml").read_text(encoding="utf-8"))
PROTOCOL = CONFIG["protocol"]
K, C, M, H = 2.053e6, 2497.0, 58.1, 0.25  # paper Table 1, front tire; the protocol's drop height


def _make_corpus():
    name = "forkride_tests_make_corpus"  # the module test_bad_inputs loads: one per process
    if name not in sys.modules:
        spec = importlib.util.spec_from_file_location(name, TESTS / "bad_inputs" / "make_corpus.py")
        module = importlib.util.module_from_spec(spec)
        sys.modules[name] = module
        spec.loader.exec_module(module)
    return sys.modules[name]


make_corpus = _make_corpus()


def _drop(**kw):
    return bounce.synthesise(K, C, M, H, fs_hz=25600, duration_s=2.0, noise_rms=0.5, highpass_hz=0.7, seed=29, **kw)


def _late(record, t0):
    i = int(np.ceil(t0 * record.fs))
    return dataclasses.replace(record, t=record.t[i:] - record.t[i], a=record.a[i:])


def test_the_issues_records_are_refused_naming_the_check_and_the_valid_drop_passes():
    good = judge_record(_drop(), M, H, PROTOCOL)
    assert good["status"] == "accepted", good["flags"]
    rec = good["result"]["recommended"]
    assert rec["k"] == pytest.approx(K, rel=0.03) and rec["c"] == pytest.approx(C, rel=0.10)
    # a 30 Hz, 2 g sine with noise (a shaker record, no drop at all)
    t = np.arange(int(1.5 * 25600)) / 25600
    sine = AccelerationRecord(t=t, a=2 * G * np.sin(2 * np.pi * 30 * t) + np.random.default_rng(3).normal(0, 0.5, len(t)),
                              fs=25600.0, source="shaker.csv")
    v = judge_record(sine, M, H, PROTOCOL)
    assert v["status"] == "rejected" and v["result"] is None
    assert "restitution" in v["reason"] and "gain energy" in v["reason"]  # energy gained, with its numbers
    assert "periodic excitation" in v["reason"]  # flight times that do not decay
    # the trigger 60 ms after the first lift-off: the first impact is missing
    kin = bounce.simulate_kinematics(K, C, M, H, t_release_s=0.05)
    late = _late(_drop(), kin.t_touch[0] + kin.contact_time_s[0] + 0.060)
    v = judge_record(late, M, H, PROTOCOL)
    assert v["status"] == "rejected"
    h_area = float(v["reason"].split("pulse area and flight times is ")[1].split(" m")[0])
    # the first recorded touchdown is the second, at e v0: the fall it implies is e^2 h0
    e = kin.v_touch[1] / kin.v_touch[0]
    assert h_area == pytest.approx(e**2 * H, rel=0.05)
    assert "first impact missing" in v["reason"]


def test_a_record_starting_inside_a_contact_is_refused():
    kin = bounce.simulate_kinematics(K, C, M, H, t_release_s=0.05)
    v = judge_record(_late(_drop(), kin.t_touch[0] + 0.4 * kin.contact_time_s[0]), M, H, PROTOCOL)
    assert v["status"] == "rejected" and "starts inside a contact" in v["reason"]


def test_a_drop_without_its_release_is_flagged_not_passed():
    # the record starts 100 ms into the fall: a tire can be identified, but the first flight cannot be
    # shown to be the fall from release
    v = judge_record(_late(_drop(), 0.05 + 0.100), M, H, PROTOCOL)
    assert v["status"] == "flagged" and [f["code"] for f in v["flags"]] == ["release_not_recorded"]
    assert v["result"]["recommended"]["k"] == pytest.approx(K, rel=0.03)


def test_a_first_fall_from_another_height_is_refused_with_both_heights():
    v = judge_record(_drop(), M, 0.32, PROTOCOL)  # a 0.25 m drop stated as 0.32 m
    assert v["status"] == "rejected"
    assert "first fall: the fall from the release to the first touchdown is 0.250 m, not the stated drop " \
           "height 0.320 m within 0.05 m" in v["reason"]


def test_the_first_fall_from_the_pulse_area_is_the_drop_height():
    # paper Eq. 2 integrated over a contact: area = v_in + v_out + g dT, independent of the tire
    for k, c, m, hp in ((K, C, M, 0.7), (1.57e6, 1661.0, 30.0, 0.0), (3.0e6, 900.0, 58.1, 1.0)):
        rec = bounce.synthesise(k, c, m, 0.22, fs_hz=12800, noise_rms=1.0, highpass_hz=hp, seed=4)
        imps = find_impacts(rec)
        assert drop_checks.first_fall_height_from_area(imps, hp) == pytest.approx(0.22, abs=0.01)


def test_the_paper_method_alone_never_passes_a_tire(monkeypatch):
    from forkride.identify import fit

    def fail(*args, **kwargs):
        raise ValueError("made to fail")

    monkeypatch.setattr(fit, "waveform_method", fail)
    monkeypatch.setattr(fit, "impacts_method", fail)
    v = judge_record(_drop(), M, H, PROTOCOL)
    assert v["result"]["recommended"]["method"] == "paper"
    assert v["status"] == "flagged" and [f["code"] for f in v["flags"]] == ["paper_method_only"]
    assert "Eq. 5-7 alone" in v["flags"][0]["message"]


def test_a_wheel_mass_is_not_in_the_record():
    # the drop of (k, c, m) and of (s k, s c, s m) are the same record: only k/m and c/m enter the
    # motion (paper Eq. 1-2), so no check on the record can see the mass; the stated mass is checked
    # against the position's reference wheel (protocol.mass_tolerance_rel) instead
    a = bounce.synthesise(K, C, M, H, fs_hz=6400, duration_s=1.0, noise_rms=0.5, seed=1)
    b = bounce.synthesise(0.5 * K, 0.5 * C, 0.5 * M, H, fs_hz=6400, duration_s=1.0, noise_rms=0.5, seed=1)
    assert np.max(np.abs(a.a - b.a)) <= 1e-9 * np.max(np.abs(a.a)) + 2 * 400 * G / 2**24


#: Records per kind: 26 of each of the eight kinds the record shows, and 8 of another wheel mass (whose
#: flag is the tire's, after a full identification): 216 records.
N_PER_KIND = {kind: 8 if kind == "other_mass" else 26 for kind in make_corpus.NOT_A_DROP_KINDS}


@pytest.fixture(scope="module")
def verdicts():
    out = []
    for kind in make_corpus.NOT_A_DROP_KINDS:
        for i in range(N_PER_KIND[kind]):
            rec, stated, what = make_corpus.not_a_drop(kind, np.random.default_rng([29, i, len(kind)]))
            out.append((kind, what, stated, judge_record(rec, stated["mass_kg"], stated["drop_height_m"], PROTOCOL)))
    return out


def test_no_record_that_is_not_a_drop_is_accepted_unflagged(verdicts):
    assert len(verdicts) >= 200
    passed = []
    for kind, what, stated, v in verdicts:
        if v["status"] == "rejected":
            assert v["reason"] and "\n" not in v["reason"]
            continue
        flags = list(v["flags"])
        if kind == "other_mass":  # the record is a drop; the tire is flagged for its mass
            result = v["result"]
            rec = result["recommended"]
            tire = {"k_n_per_m": rec["k"], "c_n_s_per_m": rec["c"], "mass_kg": stated["mass_kg"]}
            combined = {"recommended": {"count": 1}}
            flags = fit_flags(tire=tire, spec=stated, combined=combined,
                              drops=[{"path": what, "result": result, "flags": v["flags"]}], protocol=PROTOCOL,
                              reference_mass_kg=make_corpus.TIRE[stated["position"]][2])
            assert "mass" in {f["code"] for f in flags}, what
        if tire_status(flags) != "flagged":
            passed.append((kind, what))
    assert passed == []
    # the drops that are not the stated drop are refused, not merely flagged
    for kind, what, _, v in verdicts:
        if kind.startswith("late") or kind == "upside_down":
            assert v["status"] == "rejected", (what, v["flags"])
