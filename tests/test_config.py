"""config.yaml against its schema, and the README documenting every key."""

import jsonschema
import pytest
import yaml

from workflow_utils import REPO


def _keys(props, defs, prefix=""):
    for name, spec in props.items():
        if "$ref" in spec:
            spec = {**defs[spec["$ref"].rsplit("/", 1)[-1]], **spec}
        yield prefix + name
        if "properties" in spec:
            yield from _keys(spec["properties"], defs, prefix + name + ".")


@pytest.fixture(scope="module")
def schema():
    return yaml.safe_load((REPO / "workflow/schemas/config.schema.yaml").read_text())


def test_config_is_valid(schema):
    cfg = yaml.safe_load((REPO / "config.yaml").read_text())
    jsonschema.Draft202012Validator.check_schema(schema)
    jsonschema.Draft202012Validator(schema).validate(cfg)


def test_every_key_described_and_documented(schema):
    readme = (REPO / "README.md").read_text()
    keys = list(_keys(schema["properties"], schema["$defs"]))
    assert len(keys) > 40
    missing = [k for k in keys if f"`{k}`" not in readme]
    assert missing == []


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
