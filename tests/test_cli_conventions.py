"""Command-line conventions: version, help, exit statuses, verdicts, no traceback for any input."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from forkride import __version__, exports
from forkride.cli import main
from forkride.identify import bounce

FORKRIDE = Path(sys.executable).with_name("forkride")
K, C, M = 1.570e6, 1661.0, 30.0  # paper Table 1, rear tire


@pytest.fixture(scope="module")
def drops(tmp_path_factory):
    d = tmp_path_factory.mktemp("drops")
    paths = []
    for seed in (5, 6):
        rec = bounce.synthesise(K, C, M, 0.25, fs_hz=12800, noise_rms=1.0, highpass_hz=0.7, seed=seed)
        p = d / f"rear_{seed}.csv"
        exports.write_delimited(p, rec, units="g")
        paths.append(str(p))
    return paths


def _run(*argv):
    return subprocess.run([str(FORKRIDE), *argv], capture_output=True, text=True, timeout=180)


def test_version_and_help_have_no_markup():
    r = _run("--version")
    assert r.returncode == 0 and __version__ in r.stdout
    for cmd in ([], ["fit"], ["check"], ["evaluate"]):
        h = _run(*cmd, "--help")
        assert h.returncode == 0
        assert "``" not in h.stdout and ":mod:" not in h.stdout and ":func:" not in h.stdout


def test_every_argument_has_help():
    from forkride.cli import _parser

    for action in _parser()._subparsers._group_actions[0].choices.values():
        for a in action._actions:
            assert a.help, (action.prog, a.dest)


def test_fit_several_drops_pass_with_plot(drops, tmp_path, capsys):
    svg, png = tmp_path / "bounce.svg", tmp_path / "bounce.png"
    assert main(["fit", *drops, "--mass", "30", "--drop-height", "0.25", "--plot", str(svg)]) == 0
    out = capsys.readouterr().out
    assert "combined  2 drops" in out and "verdict   PASS" in out
    assert svg.read_text().lstrip().startswith("<?xml")
    assert main(["fit", drops[0], "--mass", "30", "--drop-height", "0.25", "--plot", str(png), "--json"]) == 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    out = json.loads(capsys.readouterr().out)
    assert out["schema_version"] == 1 and out["verdict"] == "PASS" and out["position"] == "rear"


def test_fit_flagged_exit_3_each_flag_on_its_line(drops, tmp_path, capsys):
    # drop height 10 % off the protocol's 0.25 m would pass a 0.05 m tolerance: a drop from 0.32 m
    high = tmp_path / "rear_high.csv"
    exports.write_delimited(high, bounce.synthesise(K, C, M, 0.32, fs_hz=12800, noise_rms=1.0, highpass_hz=0.7,
                                                    seed=5), units="g")
    assert main(["fit", str(high), "--mass", "30", "--drop-height", "0.32", "--position", "rear"]) == 3
    out = capsys.readouterr().out
    assert "verdict   FLAGGED" in out and "flag      drop_height:" in out
    # a 0.25 m drop stated as 0.32 m: its fall from release says otherwise, and it is refused
    assert main(["fit", drops[0], "--mass", "30", "--drop-height", "0.32", "--position", "rear"]) == 2
    assert "first fall: the fall from the release to the first touchdown is 0.250 m" in capsys.readouterr().err
    assert main(["fit", drops[0], "--mass", "5000", "--drop-height", "0.25", "--position", "rear",
                 "--json"]) in (2, 3)


def test_fit_bad_plot_type_refused(drops, tmp_path, capsys):
    assert main(["fit", drops[0], "--mass", "30", "--drop-height", "0.25", "--plot", str(tmp_path / "x.pdf")]) == 2
    assert "use .svg or .png" in capsys.readouterr().err


@pytest.mark.parametrize("kind", ["directory", "missing", "fifo", "unreadable", "binary"])
def test_no_traceback_for_any_input(tmp_path, kind):
    target = tmp_path / kind
    if kind == "directory":
        target.mkdir()
    elif kind == "fifo":
        os.mkfifo(target)
    elif kind == "unreadable":
        target.write_text("time,acc [g]\n0,1\n")
        target.chmod(0)
        if os.access(target, os.R_OK):
            pytest.skip("running with permissions that ignore file modes")
    elif kind == "binary":
        target.write_bytes(bytes(range(256)) * 4)
    for cmd in (["fit", str(target), "--mass", "30", "--drop-height", "0.25"], ["evaluate", str(target)],
                ["check", str(target)]):
        r = _run(*cmd)
        assert r.returncode == 2, (cmd, r.stderr)
        assert "Traceback" not in r.stderr and r.stderr.count("\n") == 1 and r.stdout == ""


def test_fit_fs_disagreeing_with_header(drops, capsys):
    assert main(["fit", drops[0], "--mass", "30", "--drop-height", "0.25", "--fs", "10000"]) == 2
    err = capsys.readouterr().err
    assert "sample rate" in err and "disagree" in err and "12800 Hz" in err and "10000 Hz" in err


def test_fit_ambiguous_channel_then_chosen(tmp_path, capsys):
    rec = bounce.synthesise(K, C, M, 0.25, fs_hz=12800, noise_rms=1.0, highpass_hz=0.7, seed=5)
    p = tmp_path / "two.csv"
    rows = [f"{t:.9g},{a / 9.80665:.9g},{0.01:.9g}" for t, a in zip(rec.t, rec.a)]
    p.write_text("time [s],wheel [g],frame [g]\n" + "\n".join(rows) + "\n")
    assert main(["fit", str(p), "--mass", "30", "--drop-height", "0.25"]) == 2
    assert "1 'wheel [g]', 2 'frame [g]'" in capsys.readouterr().err
    assert main(["fit", str(p), "--mass", "30", "--drop-height", "0.25", "--channel", "wheel", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["drops"][0]["channel"] == "wheel [g]"
