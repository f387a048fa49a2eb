"""Command-line config overrides typed as YAML, and config errors that name the key.

Snakemake reads ``--config key=value`` values as numbers or booleans only at the top level; the
values inside a nested one (``--config "analysis={duration_s: 10}"``) arrive as strings, so a valid
override would be refused as "'10' is not of type 'number'". :func:`type_overrides` reads those
strings as YAML, as config.yaml itself is read; :func:`config_problem` gives the first schema error
with the full path of the key it concerns.
"""

from __future__ import annotations

from pathlib import Path

import yaml

from forkride.pipeline.safe_yaml import schema_validator
from forkride.textsafe import console_safe

__all__ = ["config_problem", "type_overrides"]


def _yaml_value(text: str):
    if not text.strip():
        return text  # an empty string stays one (YAML would read it as null)
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError:
        return text


def type_overrides(config: dict, overrides: dict, _depth: int = 0) -> None:
    """Re-read, in ``config``, the string values nested in the ``--config`` ``overrides`` as YAML.

    Top-level values are left as Snakemake parsed them (``raw_data=2024`` stays a folder name);
    only values inside a nested mapping are re-read. ``config`` is changed in place.
    """
    for key, value in overrides.items():
        if key not in config:
            continue
        if isinstance(value, dict) and isinstance(config[key], dict):
            type_overrides(config[key], value, _depth + 1)
        elif _depth >= 1 and isinstance(value, str) and config[key] == value:
            config[key] = _yaml_value(value)
        elif _depth >= 1 and isinstance(value, list) and config[key] == value:
            config[key] = [_yaml_value(v) if isinstance(v, str) else v for v in value]


def config_problem(config: dict, schema_path: str | Path) -> str | None:
    """The first error of ``config`` against the config schema, naming the key by its full path."""
    errors = sorted(schema_validator(schema_path).iter_errors(config),
                    key=lambda e: (len(e.absolute_path), list(map(str, e.absolute_path))))
    if not errors:
        return None
    err = errors[0]
    where = ".".join(str(p) for p in err.absolute_path) or "(top level)"
    return f"config {console_safe(where)}: {console_safe(err.message)[:300]}"
