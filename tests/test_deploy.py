"""Deployment: the workflow from another working directory, with -s from elsewhere and as a module of
another workflow (without forkride installed); the lock of a killed run; the check before the first
job; the conda environment, the container definition and the dependency locks, checked statically
(no conda or docker engine is needed to run these tests)."""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
import sysconfig
import tomllib
from pathlib import Path

import pytest
import yaml
from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

from workflow_utils import REPO, copy_repo

LOCKS = ("runtime", "workflow", "test", "cluster")
ENV = dict(os.environ, MPLBACKEND="Agg", SOURCE_DATE_EPOCH="1765584000", PYTHONHASHSEED="0")


def run(python: str | Path, cwd: Path, *args: str, env: dict | None = None, timeout: float = 600):
    return subprocess.run([str(python), "-m", "snakemake", *args], cwd=cwd, env=env or ENV, capture_output=True,
                          text=True, timeout=timeout)


def planned(out: str) -> list[str]:
    """Rule names of the jobs a dry-run lists (in the Job stats table)."""
    table = out.split("Job stats:", 1)[1].split("\n\n", 1)[0]
    return [m.group(1) for m in re.finditer(r"^(\w+)\s+\d+$", table, re.M) if m.group(1) != "total"]


def study(dest: Path, *, suppliers: tuple[str, ...] | None = None, config_path: str = "config.yaml") -> Path:
    """A folder holding only a study: config.yaml and raw_data/ (a few demo suppliers)."""
    (dest / config_path).parent.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(REPO / "config.yaml", dest / config_path)
    for s in suppliers or sorted(p.name for p in (REPO / "raw_data").iterdir() if p.is_dir()):
        shutil.copytree(REPO / "raw_data" / s, dest / "raw_data" / s)
    return dest


# ---- other working directory, -s from elsewhere, module -------------------------------------------

def test_snakefile_given_with_s_from_another_directory(tmp_path):
    work = study(tmp_path / "study")
    res = run(sys.executable, tmp_path, "-s", str(REPO / "Snakefile"), "--directory", str(work),
              "--dry-run", "--quiet", "rules")
    assert res.returncode == 0, res.stderr[-3000:]
    assert {"manifest", "fit_tire", "ride", "report", "all"} <= set(planned(res.stdout + res.stderr))
    # the source files the rules read are the workflow's, found from the rule files
    res = run(sys.executable, work, "-s", str(REPO / "Snakefile"), "--dry-run", "--forceall",
              "--workflow-profile", "none")  # the default profile hides the jobs' details
    assert res.returncode == 0, res.stderr[-3000:]
    for name in ("report.html.j2", "report.css", "supplier.schema.yaml"):
        paths = set(re.findall(r"[^\s,]*" + re.escape(name), res.stdout + res.stderr))
        assert paths, name
        assert all((work / p).resolve().is_file() for p in paths), paths
        assert all(str((work / p).resolve()).startswith(str(REPO)) for p in paths), paths


def test_no_rule_names_a_source_file_relative_to_the_working_directory():
    text = "".join(re.sub(r"#.*", "", p.read_text()) for p in (REPO / "workflow" / "rules").glob("*.smk"))
    assert not re.search(r"""["']workflow/""", text)
    assert "workflow.basedir" not in text  # the main Snakefile's folder: the deploying one's in a module


def deploying_repo(root: Path, forkride: Path, suppliers: tuple[str, ...] | None = None) -> Path:
    """A repository that uses forkride as a module from a local path, laid out as snakedeploy does
    (workflow/Snakefile, config/config.yaml)."""
    dep = study(root, suppliers=suppliers, config_path="config/config.yaml")
    (dep / "workflow").mkdir()
    (dep / "workflow" / "Snakefile").write_text(
        'configfile: "config/config.yaml"\n\n\n'
        "module forkride:\n"
        "    snakefile:\n"
        f'        "{forkride / "Snakefile"}"\n'
        "    config:\n"
        "        config\n\n\n"
        "use rule * from forkride as forkride_*\n\n\n"
        "rule all:\n"
        "    default_target: True\n"
        "    input:\n"
        "        rules.forkride_all.input,\n",
        encoding="utf-8")
    return dep


def test_module_of_another_workflow_dry_run(tmp_path):
    dep = deploying_repo(tmp_path / "deploy", REPO)
    res = run(sys.executable, dep, "--dry-run", "--quiet", "rules")
    assert res.returncode == 0, res.stderr[-3000:]
    assert {"forkride_manifest", "forkride_fit_tire", "forkride_report", "all"} <= set(planned(res.stdout + res.stderr))


def python_without_forkride(venv: Path) -> Path:
    """An interpreter that has this environment's packages (Snakemake, numpy, ...) but not forkride:
    a venv whose .pth names the site-packages, so the editable install's .pth there is not read."""
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True)
    python = venv / "bin" / "python"
    site = subprocess.run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                          capture_output=True, text=True, check=True).stdout.strip()
    paths = {sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"]}
    (Path(site) / "parent-env.pth").write_text("\n".join(sorted(paths)) + "\n", encoding="utf-8")
    env = {k: v for k, v in ENV.items() if k != "PYTHONPATH"}
    check = subprocess.run([str(python), "-c", "import snakemake, numpy; import forkride"], capture_output=True,
                           text=True, env=env, cwd=venv)
    assert "No module named 'forkride'" in check.stderr, check.stderr
    return python


@pytest.mark.slow
def test_module_runs_jobs_without_forkride_installed(tmp_path):
    """A real run of a few jobs of the module form by an interpreter without forkride: the DAG and every
    job import the workflow's own scripts/forkride."""
    forkride = copy_repo(tmp_path / "forkride", raw_data=False)
    marker = tmp_path / "imports.log"
    init = forkride / "scripts" / "forkride" / "__init__.py"
    init.write_text(init.read_text(encoding="utf-8") + "\nimport os as _os\n"
                    "if _os.environ.get('FORKRIDE_IMPORT_LOG'):\n"
                    "    with open(_os.environ['FORKRIDE_IMPORT_LOG'], 'a') as _f:\n"
                    "        _f.write(__file__ + '\\n')\n", encoding="utf-8")
    dep = deploying_repo(tmp_path / "deploy", forkride, suppliers=("tablone",))
    python = python_without_forkride(tmp_path / "venv")
    env = {k: v for k, v in ENV.items() if k != "PYTHONPATH"}
    env["FORKRIDE_IMPORT_LOG"] = str(marker)
    res = run(python, dep, "--cores", "2", "results/ride/tablone/unloaded.json", env=env)
    assert res.returncode == 0, res.stderr[-4000:]
    assert json.loads((dep / "results/ride/tablone/unloaded.json").read_text())["status"] == "evaluated"
    assert (dep / "results/fits/tablone/rear.json").is_file()
    imports = marker.read_text().splitlines()
    assert len(imports) >= 4  # the DAG, manifest, two fits, the ride
    assert {str(Path(p).resolve()) for p in imports} == {str(init.resolve())}


# ---- the lock of a killed run ----------------------------------------------------------------------

def dead_pid() -> int:
    proc = subprocess.Popen([sys.executable, "-c", "pass"])
    proc.wait()
    return proc.pid


def locked_study(tmp_path: Path, owner: dict) -> Path:
    work = study(tmp_path / "study", suppliers=("tablone",))
    (work / ".snakemake" / "locks").mkdir(parents=True)
    # what Snakemake's lock holds: the files the run writes
    (work / ".snakemake" / "locks" / "0.output.lock").write_text("reports/forkride-report.pdf\n", encoding="utf-8")
    (work / ".snakemake" / "forkride-lock-owner.json").write_text(json.dumps(owner), encoding="utf-8")
    return work


def test_lock_of_a_run_that_is_gone_is_cleared(tmp_path):
    import socket

    work = locked_study(tmp_path, {"host": socket.gethostname(), "pid": dead_pid(), "start": "1"})
    res = run(sys.executable, work, "-s", str(REPO / "Snakefile"), "--dry-run", "--quiet", "rules")
    assert res.returncode == 0, res.stderr[-3000:]
    assert "cleared the lock of an interrupted run" in res.stderr
    assert not list((work / ".snakemake" / "locks").glob("*.lock"))


def test_lock_of_a_running_owner_is_kept_and_the_way_out_named(tmp_path):
    import socket

    start = Path(f"/proc/{os.getpid()}/stat").read_text().rsplit(")", 1)[1].split()[19]
    work = locked_study(tmp_path, {"host": socket.gethostname(), "pid": os.getpid(), "start": start})
    res = run(sys.executable, work, "-s", str(REPO / "Snakefile"), "--cores", "1", "--quiet", "rules")
    assert res.returncode != 0
    assert "snakemake --unlock" in res.stderr
    assert list((work / ".snakemake" / "locks").glob("*.lock"))
    assert not (work / "results").exists()


# ---- the check before the first job ---------------------------------------------------------------

@pytest.mark.parametrize("fonts", ["none", "stix only"])
def test_missing_report_font_fails_before_the_first_job_with_the_fix(tmp_path, fonts):
    import matplotlib

    work = study(tmp_path / "study", suppliers=("tablone",))
    font_dir = tmp_path / "fonts"
    font_dir.mkdir()
    if fonts == "stix only":  # a font, but not the report's
        shutil.copy(Path(matplotlib.get_data_path()) / "fonts" / "ttf" / "STIXGeneral.ttf", font_dir)
    conf = tmp_path / "fonts.conf"
    conf.write_text(f'<?xml version="1.0"?>\n<fontconfig><dir>{font_dir}</dir><cachedir>{tmp_path / "fc"}'
                    "</cachedir></fontconfig>\n", encoding="utf-8")
    env = dict(ENV, FONTCONFIG_FILE=str(conf))
    res = run(sys.executable, work, "-s", str(REPO / "Snakefile"), "--cores", "1", env=env)
    assert res.returncode != 0
    assert "DejaVu Sans" in res.stderr and "apt-get install" in res.stderr and "fonts-dejavu-core" in res.stderr
    assert not (work / "results").exists()  # no job ran


def common_smk_function(name: str):
    """A plain-Python helper of common.smk, compiled on its own (the rest needs Snakemake's globals)."""
    src = (REPO / "workflow" / "rules" / "common.smk").read_text(encoding="utf-8")
    unsafe = re.search(r"^_UNSAFE = re\.compile\(.*?\n\)\n", src, re.S | re.M).group(0)
    body = re.search(rf"^def {name}\(.*?(?=^\S)", src, re.S | re.M).group(0)
    ns = {"re": re}
    exec(unsafe + body, ns)
    return ns[name]


def test_printed_supplier_text_cannot_drive_the_terminal():
    printable = common_smk_function("printable")
    assert printable("plain text: µ m/s², Ø 0.64 m") == "plain text: µ m/s², Ø 0.64 m"
    assert printable("a\x1b[2J\x1b]0;title\x07b") == "a\\x1b[2J\\x1b]0;title\\x07b"
    assert printable("line\r\nnext\tcol\x00") == "line\\x0d\\x0anext\\x09col\\x00"
    assert printable("c1 \x9b31m and del \x7f") == "c1 \\x9b31m and del \\x7f"
    assert printable("rtl \u202eexe.fdp") == "rtl \\u202eexe.fdp"
    assert printable(ValueError("x\x1by")) == "x\\x1by"


# ---- conda environment, container, locks ----------------------------------------------------------

def locks() -> dict[str, dict[str, str]]:
    """{lock file: {canonical name: version}}, following no -r (each file's own pins)."""
    out = {}
    for name in LOCKS:
        pins = {}
        for line in (REPO / "requirements" / f"{name}.txt").read_text().splitlines():
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            if line.startswith("-r "):
                assert (REPO / "requirements" / line[3:]).is_file(), line
                continue
            m = re.fullmatch(r"([A-Za-z0-9_.-]+)==([A-Za-z0-9_.+-]+)", line)
            assert m, f"requirements/{name}.txt: not an exact pin: {line}"
            pins[canonicalize_name(m.group(1))] = m.group(2)
        out[name] = pins
    return out


def test_locks_pin_each_package_once_and_the_top_file_takes_them_all():
    by_file = locks()
    seen: dict[str, str] = {}
    for name, pins in by_file.items():
        for pkg in pins:
            assert pkg not in seen, f"{pkg} pinned in {seen.get(pkg)} and {name}"
            seen[pkg] = name
    assert {"numpy", "weasyprint", "jinja2"} <= set(by_file["runtime"])
    assert "snakemake" in by_file["workflow"] and "snakemake" not in by_file["runtime"]
    assert {"pytest", "snakemake-executor-plugin-cluster-generic"} <= set(by_file["test"])
    assert "snakemake-executor-plugin-slurm" in by_file["cluster"]
    top = [line for line in (REPO / "requirements.txt").read_text().splitlines() if line and line[0] != "#"]
    assert sorted(top) == ["-r requirements/cluster.txt", "-r requirements/test.txt"]


def test_pyproject_ranges_hold_the_locked_versions_and_the_cli_needs_no_snakemake():
    project = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]
    pinned = {pkg: v for pins in locks().values() for pkg, v in pins.items()}
    deps = [Requirement(r) for r in project["dependencies"]]
    extras = {k: [Requirement(r) for r in v] for k, v in project["optional-dependencies"].items()}
    assert set(extras) == {"report", "workflow", "test", "cluster"}
    for req in deps + [r for rs in extras.values() for r in rs]:
        if canonicalize_name(req.name) == "forkride":
            assert req.extras <= set(extras)
            continue
        assert not any(s.operator == "==" for s in req.specifier), f"{req}: a range, not a pin"
        assert req.specifier.contains(pinned[canonicalize_name(req.name)]), f"{req} excludes the locked version"
    cli = {canonicalize_name(r.name) for r in deps}
    assert not cli & {"snakemake", "weasyprint", "jinja2"}
    # the command line imports only what the package's dependencies give
    assert "snakemake" in {canonicalize_name(r.name) for r in extras["workflow"]}


#: conda-forge names of the packages whose PyPI names differ
CONDA_NAMES = {"matplotlib-base": "matplotlib"}


def test_conda_environment_names_only_packages_with_the_locked_versions():
    env = yaml.safe_load((REPO / "workflow" / "envs" / "forkride.yaml").read_text())
    assert env["channels"][0] == "conda-forge"
    runtime = locks()["runtime"]
    names = {}
    for dep in env["dependencies"]:
        assert isinstance(dep, str), f"only package names, no pip section: {dep}"
        m = re.fullmatch(r"([a-z0-9][a-z0-9_.-]*)(?:=([0-9][A-Za-z0-9_.*]*))?", dep)
        assert m, f"not a package spec: {dep}"
        names[m.group(1)] = m.group(2)
    for conda_name, version in names.items():
        pypi = canonicalize_name(CONDA_NAMES.get(conda_name, conda_name))
        if pypi in runtime:
            assert version == runtime[pypi], f"{conda_name}={version}, locked {runtime[pypi]}"
    # every direct dependency of the package and its report, and what WeasyPrint draws with
    project = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]
    direct = [Requirement(r).name for r in project["dependencies"] + project["optional-dependencies"]["report"]]
    have = {canonicalize_name(CONDA_NAMES.get(n, n)) for n in names}
    assert {canonicalize_name(n) for n in direct} <= have
    assert {"python", "pango", "fontconfig", "font-ttf-dejavu"} <= set(names)
    assert "snakemake" not in names and "forkride" not in names


def test_container_definition_needs_no_host_package():
    docker = (REPO / "workflow" / "Dockerfile").read_text()
    assert re.search(r"^FROM python:3\.11", docker, re.M)
    for pkg in ("libpango-1.0-0", "libpangoft2-1.0-0", "fonts-dejavu-core"):
        assert pkg in docker
    assert "-r requirements/workflow.txt" in docker and "COPY scripts/ scripts/" in docker
    # the Snakefile's container: line names the image the Dockerfile's build line tags
    image = re.search(r'^container: "docker://([^"]+)"', (REPO / "Snakefile").read_text(), re.M).group(1)
    assert f"-t {image} ." in docker
    # every rule runs in the conda environment too
    for smk in (REPO / "workflow" / "rules").glob("*.smk"):
        text = smk.read_text()
        assert text.count("\nrule ") == text.count('conda:\n        "../envs/forkride.yaml"'), smk.name


def test_catalog_file_and_license():
    catalog = yaml.safe_load((REPO / ".snakemake-workflow-catalog.yml").read_text())
    assert catalog["usage"]["software-stack-deployment"] == {"conda": True, "apptainer": True,
                                                            "apptainer+conda": True}
    assert "MIT License" in (REPO / "LICENSE").read_text()
    assert tomllib.loads((REPO / "pyproject.toml").read_text())["project"]["license"] == {"text": "MIT"}


def test_profiles_keep_the_lock_and_the_slurm_one_runs_as_shipped():
    default = yaml.safe_load((REPO / "profiles" / "default" / "config.yaml").read_text())
    assert "nolock" not in default and default["printshellcmds"] is False
    slurm = yaml.safe_load((REPO / "profiles" / "slurm" / "config.yaml").read_text())
    assert slurm["executor"] == "slurm" and "nolock" not in slurm
    assert not {"slurm_account", "slurm_partition"} & set(slurm.get("default-resources", {}))
