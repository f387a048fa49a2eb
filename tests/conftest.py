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

    Shared by all slow end-to-end tests (the robustness tests use the same run): returns the copy's
    path. Tests may read its outputs and run dry-runs in it; a test that changes an input restores it.
    """
    import importlib.util
    import sys

    name = "forkride_tests_corpus_runs"  # the module the robustness tests load: its run is cached
    if name not in sys.modules:
        spec = importlib.util.spec_from_file_location(name, REPO / "tests" / "bad_inputs" / "corpus_runs.py")
        sys.modules[name] = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(sys.modules[name])
    run = sys.modules[name].clean_run(tmp_path_factory)
    assert run.returncode == 0, run.stderr[-4000:]
    return run.work


#: The modules whose tests run the demo workflow themselves or compare with its run.
WORKFLOW_MODULES = {"test_bad_inputs", "test_interrupt", "test_workflow"}


@pytest.hookimpl(optionalhook=True)
def pytest_xdist_make_scheduler(config, log):
    """pytest-xdist's scheduler for ``make test`` (one process per core): every module keeps to one process
    (its module fixtures are made once), and the modules that run the demo workflow or compare with its run
    (:data:`WORKFLOW_MODULES`) share one (a process makes that run once)."""
    from xdist.scheduler import LoadScopeScheduling

    class ModuleGroups(LoadScopeScheduling):
        def _split_scope(self, nodeid: str) -> str:
            path = nodeid.split("::", 1)[0]
            return "workflow" if Path(path).stem in WORKFLOW_MODULES else path

    return ModuleGroups(config, log)
