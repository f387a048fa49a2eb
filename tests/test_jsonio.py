"""Result files: deterministic serialisation and atomic writes."""

import json
import os
import stat

import numpy as np
import pandas as pd
import pytest

from forkride.pipeline import jsonio


def test_dumps_is_deterministic_and_rounds():
    a = {"b": np.float64(1 / 3), "a": [np.int64(2), np.nan, np.inf], "c": np.array([0.1 + 0.2])}
    b = dict(reversed(list(a.items())))
    assert jsonio.dumps(a) == jsonio.dumps(b)
    data = json.loads(jsonio.dumps(a))
    assert data == {"a": [2, None, None], "b": 0.3333333333, "c": [0.3]}


def test_atomic_write_leaves_no_partial_file(tmp_path, monkeypatch):
    target = tmp_path / "out.json"
    jsonio.write_json(target, {"x": 1})
    umask = os.umask(0)
    os.umask(umask)
    assert stat.S_IMODE(target.stat().st_mode) == 0o666 & ~umask  # an ordinary file, not 0600
    (tmp_path / ".out.json.partial").write_text("{ stale")  # left by a killed run
    jsonio.write_json(target, {"x": 1})
    assert [p.name for p in tmp_path.iterdir()] == ["out.json"]

    def boom(*_):
        raise KeyboardInterrupt

    monkeypatch.setattr(os, "replace", boom)
    with pytest.raises(KeyboardInterrupt):
        jsonio.write_json(target, {"x": 2})
    assert json.loads(target.read_text())["x"] == 1  # the old complete file stays
    assert [p.name for p in tmp_path.iterdir()] == ["out.json"]


def test_csv_fixed_format(tmp_path):
    jsonio.write_csv(tmp_path / "t.csv", pd.DataFrame({"t_s": [0.0, 1 / 3], "n": [1, 2]}))
    assert (tmp_path / "t.csv").read_text() == "t_s,n\n0,1\n0.3333333333,2\n"


def test_read_table_reads_numbers_as_arrays_and_text_as_written(tmp_path):
    """Without pandas: a table of numbers as float arrays (the numbers pandas reads), any other table as
    the cells' text (an empty cell None); a skipped job's empty file, a header alone."""
    jsonio.write_csv(tmp_path / "n.csv", {"t_s": [0.0, 1 / 3, 2.5], "a": [1.234567891e-30, -2.0, 7.5e12]})
    table = jsonio.read_table(tmp_path / "n.csv")
    assert list(table) == ["t_s", "a"]
    frame = pd.read_csv(tmp_path / "n.csv")
    for name in table:
        assert table[name].dtype == float
        np.testing.assert_array_equal(table[name], frame[name].to_numpy())
    jsonio.write_csv(tmp_path / "t.csv", {"supplier": ["007", "_reference"], "case": ["1", "a,b"],
                                          "a_w": [0.5, float("nan")]})
    assert jsonio.read_table(tmp_path / "t.csv") == {"supplier": ["007", "_reference"], "case": ["1", "a,b"],
                                                     "a_w": ["0.5", None]}
    (tmp_path / "e.csv").write_text("")
    assert jsonio.read_table(tmp_path / "e.csv") == {}
    (tmp_path / "h.csv").write_text("t_s,measured_m_s2\n")
    assert {k: len(v) for k, v in jsonio.read_table(tmp_path / "h.csv").items()} == {"t_s": 0, "measured_m_s2": 0}


@pytest.mark.parametrize("columns", [
    {"t_s": np.array([0.0, 1 / 3, 2.5e-12]), "a": np.array([np.nan, -np.inf, 7.5e12])},  # all float arrays
    {"a": np.array([np.nan, 1.0, 2.0])},  # one float column with an empty cell
    {"x": np.array([0.1, 0.2], dtype=np.float32), "n": np.array([1, 2]), "s": ["p,q", 'r"s']},  # mixed
    {"f": [0.1, None, 3.0], "b": [True, False, True], "i": [np.int64(4), 5, 6]},  # Python lists
])
def test_csv_of_a_dict_is_the_text_pandas_writes(tmp_path, columns):
    jsonio.write_csv(tmp_path / "d.csv", columns)
    text = pd.DataFrame(columns).to_csv(index=False, float_format=f"%.{jsonio.SIGNIFICANT_DIGITS}g",
                                        lineterminator="\n")
    assert (tmp_path / "d.csv").read_text() == text
