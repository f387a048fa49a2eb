"""Signal checks of the identification (clipping without a flat top, hum, dropouts, methods
disagreeing) and the protocol keys the identification takes from config.yaml."""

import os

import numpy as np
import pytest
import yaml

from forkride import exports, identify
from forkride.errors import InputError
from forkride.identify import bounce, plausibility
from forkride.pipeline import stages
from forkride.pipeline.manifest import manifest_record
from forkride.pipeline.quality import fit_flags

G = 9.80665
TIRES = {"front": (2.053e6, 2497.0, 58.1), "rear": (1.570e6, 1661.0, 30.0)}
CONFIG = yaml.safe_load(open(os.path.join(os.path.dirname(__file__), "..", "config.yaml"), encoding="utf-8"))


def _rec(pos="front", seed=0, fs=6400, noise=0.5, hp=0.7, duration=1.3):
    k, c, m = TIRES[pos]
    return bounce.synthesise(k, c, m, 0.25, fs_hz=fs, duration_s=duration, noise_rms=noise, highpass_hz=hp,
                             seed=seed, pre_trigger_s=0.05)


def _with(rec, a):
    import dataclasses

    return dataclasses.replace(rec, a=a)


@pytest.mark.parametrize("pos", ["front", "rear"])
@pytest.mark.parametrize("fs, noise, hp, seed", [(6400, 0.5, 0.7, 1), (12800, 2.0, 0.0, 2), (25600, 0.2, 7.0, 3),
                                                 (4000, 1.0, 0.7, 4)])
def test_good_records_raise_no_signal_flag(pos, fs, noise, hp, seed):
    res = identify.identify_record(_rec(pos, seed, fs, noise, hp), TIRES[pos][2], 0.25)
    assert res["signal_flags"] == [] and res["repaired_samples"] == []
    assert plausibility.method_disagreement(res["methods"], CONFIG["protocol"]["max_method_disagreement_rel"]) == []


def test_soft_clipping_flagged_and_methods_disagree():
    rec = _rec()
    a = np.minimum(rec.a, 0.8 * rec.a.max()) + np.random.default_rng(0).normal(0, 0.5, len(rec.a))
    res = identify.identify_record(_with(rec, a), 58.1, 0.25)
    assert [f["code"] for f in res["signal_flags"]] == ["clipped_plateau"]
    # the pulse shape no longer fits the contact model: the waveform fit either disagrees with the
    # flight times or runs away from the touchdown speed of the drop height and is not used
    flags = plausibility.method_disagreement(res["methods"], 0.15)
    assert (flags and "damping" in flags[0]["message"]) or "ran away" in res["methods"]["waveform"]["error"]
    assert res["recommended"]["method"] != "waveform" or flags


@pytest.mark.parametrize("f_hz", [50.0, 60.0, 150.0])
def test_mains_hum_flagged_with_its_frequency(f_hz):
    rec = _rec()
    res = identify.identify_record(_with(rec, rec.a + 0.3 * G * np.sin(2 * np.pi * f_hz * rec.t)), 58.1, 0.25)
    (flag,) = [f for f in res["signal_flags"] if f["code"] == "spectral_line"]
    found = float(flag["message"].split(" Hz line")[0].rsplit(" ", 1)[1])
    assert found == pytest.approx(f_hz, rel=0.03), flag["message"]


@pytest.mark.parametrize("value_g", [-200.0, 150.0])
def test_isolated_dropout_repaired_not_read_as_polarity(value_g):
    rec = _rec()
    a = rec.a.copy()
    a[3000] = value_g * G
    res = identify.identify_record(_with(rec, a), 58.1, 0.25)
    assert [f["code"] for f in res["signal_flags"]] == ["dropout_repaired"]
    assert res["recommended"]["k"] == pytest.approx(2.053e6, rel=0.02)
    # a sensor really mounted upside down is still refused
    with pytest.raises(InputError, match="upside down"):
        identify.identify_record(_with(rec, -rec.a), 58.1, 0.25)


def test_natural_frequency_band_comes_from_the_caller():
    rec = _rec()  # 29.9 Hz
    assert identify.identify_record(rec, 58.1, 0.25)["natural_frequency_hz"] == pytest.approx(29.9, abs=0.3)
    with pytest.raises(InputError, match="outside 40-200 Hz"):
        identify.identify_record(rec, 58.1, 0.25, natural_frequency_band_hz=(40.0, 200.0))


@pytest.mark.parametrize("kw", [{"max_nrmse": 1e-4}, {"max_ci_rel": 1e-6}])
def test_recommendation_limits_come_from_the_caller(kw):
    rec = _rec()
    assert identify.identify_record(rec, 58.1, 0.25)["recommended"]["method"] == "waveform"
    assert identify.identify_record(rec, 58.1, 0.25, **kw)["recommended"]["method"] == "impacts"


@pytest.fixture
def one_supplier(tmp_path, supplier_schema):
    d = tmp_path / "raw_data" / "acme"
    d.mkdir(parents=True)
    exports.write_delimited(d / "front_1.csv", _rec(), time_column=False)
    (d / "supplier.yaml").write_text(yaml.safe_dump({"manufacturer": "Acme", "positions": {"front": {
        "model": "A", "size": "7.00-12", "mass_kg": 58.1, "drop_height_m": 0.25, "files": ["front_1.csv"]}}}),
        encoding="utf-8")
    cwd = os.getcwd()
    os.chdir(tmp_path)
    yield manifest_record("raw_data/acme", supplier_schema, max_file_bytes=2**26)
    os.chdir(cwd)


def _fit(record, **protocol):
    return stages.fit_position(record, "front", reference_tires=CONFIG["reference_tires"],
                               protocol={**CONFIG["protocol"], **protocol}, max_file_bytes=2**26)[0]


def test_fit_stage_passes_the_protocol_keys(one_supplier):
    assert _fit(one_supplier)["recommended"]["method"] == "waveform"
    assert _fit(one_supplier, max_nrmse=1e-4)["recommended"]["method"] == "impacts"
    assert _fit(one_supplier, max_ci_rel=1e-6)["recommended"]["method"] == "impacts"
    refused = _fit(one_supplier, natural_frequency_band_hz=[40.0, 200.0])
    assert refused["status"] == "rejected" and "outside 40-200 Hz" in refused["drops"][0]["reason"]


def test_an_unstated_diameter_is_the_configured_reference_tires(one_supplier):
    assert one_supplier["positions"]["front"]["diameter_m"] is None
    assert _fit(one_supplier)["tire"]["diameter_m"] == CONFIG["reference_tires"]["front"]["diameter_m"]
    refs = {**CONFIG["reference_tires"], "front": {**CONFIG["reference_tires"]["front"], "diameter_m": 0.7}}
    got = stages.fit_position(one_supplier, "front", reference_tires=refs, protocol=CONFIG["protocol"],
                              max_file_bytes=2**26)[0]
    assert got["tire"]["diameter_m"] == 0.7


def test_method_disagreement_tolerance_comes_from_the_protocol(one_supplier):
    fit = _fit(one_supplier)
    assert not any(f["code"] == "method_disagreement" for f in fit["flags"])
    args = dict(tire=fit["tire"], spec=one_supplier["positions"]["front"], combined=fit["combined"],
                drops=[d for d in fit["drops"] if d["status"] == "accepted"], reference_mass_kg=58.1)
    flags = fit_flags(**args, protocol={**CONFIG["protocol"], "max_method_disagreement_rel": 1e-4})
    assert any(f["code"] == "method_disagreement" for f in flags)
