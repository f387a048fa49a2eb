from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def repo() -> Path:
    return REPO


@pytest.fixture(scope="session")
def supplier_schema(repo) -> Path:
    return repo / "workflow" / "schemas" / "supplier.schema.yaml"


@pytest.fixture(scope="session")
def demo_run(tmp_path_factory):
    """One complete workflow run on a temporary copy of the repository and its demo data.

    Shared by the slow end-to-end tests: returns the copy's path. Tests may read its outputs and
    run dry-runs in it; a test that changes inputs must restore what it relies on itself.
    """
    from workflow_utils import copy_repo, snakemake

    work = copy_repo(tmp_path_factory.mktemp("demo-run") / "forkride")
    res = snakemake(work, "--cores", "2")
    assert res.returncode == 0, res.stderr[-4000:]
    return work
