"""A config section as a typed, immutable object: :class:`Section`, the base of the study's sections.

A section is a frozen dataclass whose fields are the keys of its part of ``config.yaml``
(:mod:`forkride.study`). :meth:`Section.coerce` builds it from a mapping, field by field, by the fields'
annotations (sections, optional values, tuples, mappings of entries, numbers, text and flags);
:meth:`Section.as_dict` gives it back as plain data.

Library calls may pass a section as the mapping config.yaml holds: the public functions of the model
take either and read it through the section's :meth:`Section.coerce`. A missing key or a value of the
wrong kind is then an error naming its full config path, e.g. ``ranking.track.bars``.

Only the standard library is imported here.
"""

from __future__ import annotations

import dataclasses
import math
import types
import typing
from typing import Mapping

T = typing.TypeVar("T", bound="Section")


class Section:
    """Base of the config sections: built from a mapping, field by field, by their annotations."""

    #: the section's path in config.yaml, for error messages
    PATH: typing.ClassVar[str] = ""

    @classmethod
    def coerce(cls: type[T], value, path: str | None = None) -> T:
        """``value`` if it is already this section, else the section built from the mapping ``value``."""
        if isinstance(value, cls):
            return value
        return _build(cls, value, cls.PATH if path is None else path)

    def as_dict(self) -> dict:
        """The section as plain data (lists for tuples), as config.yaml would hold it."""
        return _plain(self)


def _plain(value):
    if dataclasses.is_dataclass(value):
        return {f.name: _plain(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, Mapping):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (tuple, list)):
        return [_plain(v) for v in value]
    return value


def _convert(tp, value, path: str):
    """``value`` as type ``tp`` (an annotation of a section field), or ValueError naming ``path``."""
    origin = typing.get_origin(tp)
    if isinstance(tp, type) and issubclass(tp, Section):
        return _build(tp, value, path)
    if origin in (typing.Union, types.UnionType):  # ``X | None``: a section or value that may be null
        args = typing.get_args(tp)
        if value is None and type(None) in args:
            return None
        others = [a for a in args if a is not type(None)]
        if len(others) != 1:
            raise TypeError(f"{path}: no conversion for {tp!r}")
        return _convert(others[0], value, path)
    if origin is tuple:
        if isinstance(value, (str, bytes)) or not isinstance(value, (list, tuple)):
            raise ValueError(f"The parameter '{path}' must be a list, got {value!r}.")
        item = typing.get_args(tp)[0]
        return tuple(_convert(item, v, f"{path}[{i}]") for i, v in enumerate(value))
    if origin is dict:
        if not isinstance(value, Mapping):
            raise ValueError(f"The parameter '{path}' must be a mapping, got {value!r}.")
        item = typing.get_args(tp)[1]
        return {str(k): _convert(item, v, f"{path}.{k}") for k, v in value.items()}
    if tp is bool:
        if not isinstance(value, bool):
            raise ValueError(f"The parameter '{path}' must be true or false, got {value!r}.")
        return value
    if tp in (int, float):
        if isinstance(value, bool) or not isinstance(value, (int, float)) or (tp is int and value != int(value)):
            raise ValueError(f"The parameter '{path}' must be {'an integer' if tp is int else 'a number'}, "
                             f"got {value!r}.")
        if not math.isfinite(value):
            raise ValueError(f"The parameter '{path}' must be finite, got {value!r}.")
        return tp(value)
    if tp is str:
        if not isinstance(value, str):
            raise ValueError(f"The parameter '{path}' must be text, got {value!r}.")
        return value
    raise TypeError(f"{path}: no conversion for {tp!r}")  # a field type this module does not handle


def _build(cls, value, path: str):
    if not isinstance(value, Mapping):
        raise ValueError(f"The parameter '{path}' must be a mapping, got {type(value).__name__}.")
    hints = typing.get_type_hints(cls)
    fields = dataclasses.fields(cls)
    names = [f.name for f in fields]
    unknown = sorted(set(value) - set(names))
    if unknown:
        raise ValueError(f"The parameter '{_join(path, unknown[0])}' is not a setting of this study.")
    # a field with a default is an optional key of the schema (vehicle.seat, vehicle.seat.source)
    missing = [f.name for f in fields if f.name not in value
               and f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING]
    if missing:
        raise ValueError(f"The parameter '{_join(path, missing[0])}' is missing.")
    return cls(**{n: _convert(hints[n], value[n], _join(path, n)) for n in names if n in value})


def _join(path: str, key: str) -> str:
    return f"{path}.{key}" if path else key


def _band(path: str, band: tuple) -> None:
    if len(band) != 2 or not band[0] < band[1]:
        raise ValueError(f"The parameter '{path}' must be [low, high] with low < high, got {list(band)}.")
