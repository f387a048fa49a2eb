"""config.yaml against its schema, and docs/configuration.md documenting every key.

The key table of docs/configuration.md is generated from the schema: ``python tests/test_config.py``
rewrites it; the test fails when the page's table differs from the schema's, or when config.yaml
holds a key the page does not document.
"""

import json
import re
import sys

import jsonschema
import pytest
import yaml

from workflow_utils import REPO


@pytest.fixture(scope="module")
def schema():
    return yaml.safe_load((REPO / "workflow/schemas/config.schema.yaml").read_text())


def test_config_is_valid(schema):
    cfg = yaml.safe_load((REPO / "config.yaml").read_text())
    jsonschema.Draft202012Validator.check_schema(schema)
    jsonschema.Draft202012Validator(schema).validate(cfg)


DOC = REPO / "docs" / "configuration.md"
TABLE_START = "<!-- key table: generated from workflow/schemas/config.schema.yaml by tests/test_config.py -->"
TABLE_END = "<!-- end of key table -->"
#: the placeholder the page writes for a load case's key
CASE = "<case>"


def _rows(props, defs, required=(), prefix=""):
    """(key, spec, required) for every key of the schema, depth first, in schema order."""
    for name, spec in props.items():
        if "$ref" in spec:
            spec = {**defs[spec["$ref"].rsplit("/", 1)[-1]], **spec}
        yield prefix + name, spec, name in required
        if "properties" in spec:
            yield from _rows(spec["properties"], defs, spec.get("required", ()), prefix + name + ".")
        extra = spec.get("additionalProperties")
        if isinstance(extra, dict) and "$ref" in extra:
            case = defs[extra["$ref"].rsplit("/", 1)[-1]]
            yield from _rows(case["properties"], defs, case.get("required", ()), f"{prefix}{name}.{CASE}.")


def _value(v) -> str:
    if isinstance(v, bool):
        return str(v).lower()
    if isinstance(v, str):
        return v if v else '""'
    if isinstance(v, list):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if isinstance(v, float) and v == int(v) and abs(v) < 1e6:
        return str(int(v))
    return f"{v:g}" if isinstance(v, (int, float)) else json.dumps(v)


def _allowed(spec) -> str:
    parts = []
    for key, sign in (("exclusiveMinimum", ">"), ("minimum", "≥"), ("exclusiveMaximum", "<"), ("maximum", "≤")):
        if key in spec:
            parts.append(f"{sign} {_value(spec[key])}")
    if "enum" in spec:
        parts.append(" / ".join(map(str, spec["enum"])))
    if "propertyNames" in spec:
        parts.append(f"keys match `{spec['propertyNames']['pattern']}`")
    return ", ".join(parts)


def config_table(schema) -> str:
    """The page's key table, from the schema: key, meaning, default, allowed values."""
    lines = ["| key | meaning | default | allowed |", "| --- | --- | --- | --- |"]
    for key, spec, required in _rows(schema["properties"], schema["$defs"], schema.get("required", ())):
        is_section = spec.get("type") == "object" and "properties" in spec
        default = "" if is_section else ("required" if required and "default" not in spec
                                         else _value(spec.get("default", "")) if "default" in spec else "")
        meaning = " ".join(spec.get("description", "").split()).replace("|", "\\|")
        lines.append(f"| `{key}` | {meaning} | {default} | {_allowed(spec)} |")
    return "\n".join(lines)


def _config_keys(node, prefix=""):
    for name, value in node.items():
        key = prefix + name
        yield key
        if isinstance(value, dict):
            if key.endswith("load_cases"):
                for case in value.values():
                    yield from _config_keys(case, f"{key}.{CASE}.")
            else:
                yield from _config_keys(value, key + ".")


def _documented(text: str) -> list[str]:
    return re.findall(r"^\| `([^`]+)` \|", text, flags=re.M)


def test_every_key_described_and_documented(schema):
    text = DOC.read_text(encoding="utf-8")
    assert TABLE_START in text and TABLE_END in text, f"{DOC}: the key table's markers are missing"
    table = text.split(TABLE_START, 1)[1].split(TABLE_END, 1)[0].strip()
    keys = [k for k, _, _ in _rows(schema["properties"], schema["$defs"])]
    assert len(keys) > 40
    assert all(spec.get("description") for _, spec, _ in _rows(schema["properties"], schema["$defs"]))
    documented = _documented(table)
    assert sorted(set(keys) - set(documented)) == [], "schema keys missing from docs/configuration.md"
    assert sorted(set(documented) - set(keys)) == [], "documented keys the schema does not have"
    assert table == config_table(schema), "docs/configuration.md is stale: run python tests/test_config.py"
    config = yaml.safe_load((REPO / "config.yaml").read_text())
    assert sorted(set(_config_keys(config)) - set(documented)) == [], "config.yaml keys not documented"


def test_the_key_check_sees_a_missing_and_an_invented_key(schema):
    """The comparison above fails in both directions (an independent check of the check)."""
    table = config_table(schema)
    documented = set(_documented(table))
    assert "max_test_age_years" in documented and f"vehicle.load_cases.{CASE}.label" in documented
    dropped = "\n".join(ln for ln in table.splitlines() if not ln.startswith("| `max_test_age_years` |"))
    assert set(_documented(dropped)) == documented - {"max_test_age_years"}
    assert "road.not_a_key" not in documented


@pytest.mark.parametrize("path, value", [
    (("analysis", "fs_hz"), 10.0),
    (("road", "speed_m_per_s"), -1.0),
    (("vehicle", "load_cases", "unloaded", "body_mass_kg"), 0.0),
    (("road", "model"), "bumpy"),
    (("vehicle", "mount", "k_front_n_per_m"), "1.0e8"),  # YAML 1.1 reads 1.0e8 as a string
])
def test_out_of_bounds_values_are_refused(schema, path, value):
    cfg = yaml.safe_load((REPO / "config.yaml").read_text())
    node = cfg
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.Draft202012Validator(schema).validate(cfg)


if __name__ == "__main__":  # rewrite the page's key table from the schema
    text = DOC.read_text(encoding="utf-8")
    head, rest = text.split(TABLE_START, 1)
    tail = rest.split(TABLE_END, 1)[1]
    schema_ = yaml.safe_load((REPO / "workflow/schemas/config.schema.yaml").read_text())
    DOC.write_text(f"{head}{TABLE_START}\n{config_table(schema_)}\n{TABLE_END}{tail}", encoding="utf-8")
    sys.exit(0)
