"""Plain YAML only, bounded: the loader for files that come from outside (supplier manifests).

:class:`UniqueKeyLoader` is a safe loader that refuses duplicate keys, non-text keys, aliases and
YAML nested deeper than :data:`MAX_YAML_DEPTH` or larger than :data:`MAX_YAML_NODES` nodes;
:func:`flow_depth` bounds the nesting of ``[`` and ``{`` before PyYAML's scanner sees the text.
"""

from __future__ import annotations

import functools
from pathlib import Path

import numpy as np
import yaml

#: Bounds of a manifest's YAML: nesting depth and number of nodes (a manifest has about 4 levels and
#: 40 nodes); beyond them the YAML is refused before it is built (no recursion, no memory blow-up).
MAX_YAML_DEPTH = 16
MAX_YAML_NODES = 1000


class UniqueKeyLoader(yaml.SafeLoader):
    """Safe loader that refuses duplicate mapping keys (PyYAML keeps the last one silently) and
    aliases (a manifest needs none, and nested aliases expand exponentially: "billion laughs")."""

    def compose_node(self, parent, index):
        mark = self.peek_event().start_mark
        if self.check_event(yaml.events.AliasEvent):
            raise yaml.composer.ComposerError(None, None, "YAML aliases (*name) are not allowed", mark)
        self._depth = getattr(self, "_depth", 0) + 1
        self._nodes = getattr(self, "_nodes", 0) + 1
        if self._depth > MAX_YAML_DEPTH:
            raise yaml.composer.ComposerError(None, None, f"YAML nested deeper than {MAX_YAML_DEPTH} levels", mark)
        if self._nodes > MAX_YAML_NODES:
            raise yaml.composer.ComposerError(None, None, f"YAML of more than {MAX_YAML_NODES} nodes", mark)
        try:
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


def flow_depth(text: str) -> int:
    """Deepest nesting of ``[`` and ``{`` in ``text`` (quotes ignored: a bound, not a parse).

    PyYAML's scanner keeps a possible simple key per open flow collection and revisits them all at
    every token, so thousands of nested brackets cost quadratic time before the composer's depth
    bound is reached; this linear pass refuses them first.
    """
    b = np.frombuffer(text.encode("utf-8"), dtype=np.uint8)
    step = np.isin(b, (ord("["), ord("{"))).astype(np.int64) - np.isin(b, (ord("]"), ord("}")))
    if not step.any():
        return 0
    c = np.cumsum(step)
    # a walk reflected at 0 (a stray closing bracket does not make the depth negative)
    return int(np.max(c - np.minimum(np.minimum.accumulate(c), 0)))


def _construct_mapping(loader, node, deep=False):
    keys = set()
    for key_node, _ in node.value:
        if not isinstance(key_node, yaml.ScalarNode) or key_node.tag != yaml.resolver.BaseResolver.DEFAULT_SCALAR_TAG:
            kind = {yaml.SequenceNode: "a list", yaml.MappingNode: "a mapping"}.get(type(key_node), "not text")
            raise yaml.constructor.ConstructorError(
                None, None, f"mapping key is {kind}: keys must be plain text", key_node.start_mark
            )
        key = loader.construct_object(key_node, deep=deep)
        if key in keys:
            raise yaml.constructor.ConstructorError(
                None, None, f"duplicate key {key!r}", key_node.start_mark
            )
        keys.add(key)
    return yaml.SafeLoader.construct_mapping(loader, node, deep=deep)


UniqueKeyLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)


def load_plain_yaml(source: str, raw: bytes):
    """A manifest's bytes as plain data: UTF-8, nesting bounded, plain YAML only (:class:`UniqueKeyLoader`).

    Raises :class:`forkride.errors.InputError` naming ``source`` and the ``encoding`` or ``YAML`` field.
    """
    from forkride.errors import InputError
    from forkride.textsafe import console_safe

    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(source, "encoding", f"not UTF-8 text (byte {exc.start})") from None
    if flow_depth(text) > 4 * MAX_YAML_DEPTH:
        raise InputError(source, "YAML", f"YAML nested deeper than {MAX_YAML_DEPTH} levels (only plain YAML is accepted)")
    try:
        return yaml.load(text, Loader=UniqueKeyLoader)  # noqa: S506 - a SafeLoader subclass
    except RecursionError:
        raise InputError(source, "YAML", "nested too deeply") from None
    except yaml.YAMLError as exc:
        problem = getattr(exc, "problem", None) or str(exc)
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}" if mark is not None else ""
        raise InputError(source, "YAML", f"{console_safe(problem)}{where} (only plain YAML is accepted)") from None


def schema_validator(schema_path: str | Path):
    """A JSON-schema validator (Draft 2020-12) of the YAML schema at ``schema_path``, parsed once per
    version of the file: the Snakefile loads every supplier's manifest when it builds the jobs, and
    parsing the schema each time cost more than the manifests themselves."""
    stat = Path(schema_path).stat()
    return _validator(str(schema_path), stat.st_mtime_ns, stat.st_size)


@functools.lru_cache(maxsize=8)
def _validator(schema_path: str, mtime_ns: int, size: int):
    import jsonschema  # only the manifest job and the Snakefile validate

    return jsonschema.Draft202012Validator(yaml.safe_load(Path(schema_path).read_text(encoding="utf-8")))
