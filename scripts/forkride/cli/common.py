"""What the commands share: exit statuses, the project's files, the configuration, the JSON records."""

from __future__ import annotations

import re
import sys
from pathlib import Path

from forkride.errors import InputError

EXIT_PASS, EXIT_REFUSED, EXIT_FLAGGED = 0, 2, 3
UNITS = ["m/s^2", "g", "mm/s^2"]
#: Where the project's own files are found when the command is run outside the project folder.
_PROJECT = Path(__file__).resolve().parents[3]
#: The project's k/c keys and the unit-carrying names the command line's JSON uses for them.
_KC_UNITS = {"k": "n_per_m", "c": "n_s_per_m"}


def error(exc) -> None:
    print(f"forkride: error: {exc}", file=sys.stderr)


def find(given, *names) -> Path:
    if given is not None:
        return Path(given)
    for base in (Path.cwd(), _PROJECT):
        cand = base.joinpath(*names)
        if cand.is_file():
            return cand
    raise InputError("/".join(names), "file", "not found here nor in the project; give it (--config/--schema)")


def load_config(path):
    """The study's ``protocol`` and ``reference_tires`` (typed) from the configuration file ``path``."""
    import yaml

    from forkride.study import Protocol, ReferenceTires

    src = str(path)
    try:
        data = yaml.safe_load(Path(path).read_text(encoding="utf-8"))
    except OSError as exc:
        raise InputError(src, "file", f"cannot be read ({exc.strerror})") from None
    except (UnicodeDecodeError, yaml.YAMLError) as exc:
        raise InputError(src, "YAML", f"not a readable configuration ({type(exc).__name__})") from None
    if not isinstance(data, dict) or "protocol" not in data or "reference_tires" not in data:
        raise InputError(src, "protocol", "the configuration has no protocol and reference_tires sections")
    try:
        return Protocol.coerce(data["protocol"]), ReferenceTires.coerce(data["reference_tires"])
    except ValueError as exc:
        raise InputError(src, "protocol", str(exc)) from None


def with_units(obj):
    """A copy of ``obj`` with the stiffness and damping keys named with their units (``k`` ->
    ``k_n_per_m``, ``c_ci95`` -> ``c_ci95_n_s_per_m``), as the project's other records name them."""
    if isinstance(obj, dict):
        out = {}
        for key, val in obj.items():
            m = re.fullmatch(r"(k|c)((?:_(?:ci95|mean|std|median|start))*)", str(key))
            out[f"{m.group(1)}{m.group(2)}_{_KC_UNITS[m.group(1)]}" if m else key] = with_units(val)
        return out
    if isinstance(obj, list):
        return [with_units(v) for v in obj]
    return obj


def dumps(obj) -> str:
    from forkride.pipeline import jsonio

    return jsonio.dumps({"schema_version": jsonio.SCHEMA_VERSION, **obj})
