from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def repo() -> Path:
    return REPO


@pytest.fixture(scope="session")
def supplier_schema(repo) -> Path:
    return repo / "workflow" / "schemas" / "supplier.schema.yaml"
