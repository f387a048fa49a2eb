"""A supplier folder's ``supplier.yaml`` manifest and its export files, loaded defensively (the data folder
as a whole: :mod:`forkride.pipeline.suppliers`).

Supplier data comes from outside the company. Everything here refuses rather than guesses:
YAML is loaded safely (no custom tags, no duplicate keys), the manifest is validated against
``workflow/schemas/supplier.schema.yaml``, and file references must stay inside the supplier's own
folder (no ``..``, no absolute paths, no symlinks leading out). A problem with one export file
rejects that file only; a problem with the manifest rejects the supplier. Both are reported.
"""

from __future__ import annotations

import dataclasses
import datetime as dt
import hashlib
import math
import os
import re
from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath


from forkride.errors import InputError
from forkride.pipeline.dates import parse_iso_date
from forkride.pipeline.safe_yaml import load_plain_yaml, schema_validator
from forkride.textsafe import console_safe, normalise_name, text_flags, visible

#: Supplier ids become folder and file names: lower-case letters, digits, ``_`` and ``-`` (the
#: workflow's wildcard constraint), at most 64 characters.
SUPPLIER_ID_PATTERN = "[a-z0-9][a-z0-9_-]*"
SLUG_RE = re.compile(rf"^(?=.{{1,64}}$){SUPPLIER_ID_PATTERN}$")
MANIFEST_NAME = "supplier.yaml"
#: A manifest is a few hundred bytes; anything this large is not one.
MAX_MANIFEST_BYTES = 256 * 1024
POSITIONS = ("front", "rear")
#: Free-text fields shown to people: checked for hidden characters, shown in their visible form.
TEXT_FIELDS = ("manufacturer", "contact", "notes")


@dataclass(frozen=True)
class ExportFile:
    """One export file named by a manifest, accepted for reading or refused with a reason."""

    position: str
    name: str  # as written in the manifest
    path: str  # posix path relative to the working directory, "" if unresolvable
    status: str  # "accepted" | "rejected"
    reason: str = ""
    sha256: str = ""
    bytes: int = 0
    drop_height_m: float | None = None  # this drop's own height; None: the position's


@dataclass(frozen=True)
class PositionSpec:
    position: str
    model: str
    size: str
    diameter_m: float | None  # None: not stated (the reference tire's, from config, is used)
    mass_kg: float
    drop_height_m: float
    fs_hz: float | None
    units: str | None
    files: tuple[ExportFile, ...]
    channel: str | int | None = None

    @property
    def accepted(self) -> tuple[ExportFile, ...]:
        return tuple(f for f in self.files if f.status == "accepted")


@dataclass(frozen=True)
class Manifest:
    supplier: str
    path: str
    sha256: str
    manufacturer: str  # visible form (:func:`forkride.textsafe.visible`)
    contact: str = ""
    notes: str = ""
    positions: dict = field(default_factory=dict)  # position -> PositionSpec
    #: :func:`forkride.textsafe.normalise_name` of the manufacturer: the form names are compared in
    manufacturer_key: str = ""
    #: hidden characters found in supplier text: ``{"field", "code", "message"}`` each
    text_flags: tuple = ()
    #: the manifest's ``test_date`` as ``YYYY-MM-DD``, "" if not given
    test_date: str = ""

    def to_dict(self) -> dict:
        return {
            "supplier": self.supplier,
            "status": "accepted",
            "reason": "",
            "manifest_path": self.path,
            "manifest_sha256": self.sha256,
            "manufacturer": self.manufacturer,
            "manufacturer_key": self.manufacturer_key,
            "text_flags": [dict(f) for f in self.text_flags],
            "contact": self.contact,
            "notes": self.notes,
            "test_date": self.test_date,
            "positions": {
                pos: {
                    "model": spec.model,
                    "size": spec.size,
                    "diameter_m": spec.diameter_m,
                    "mass_kg": spec.mass_kg,
                    "drop_height_m": spec.drop_height_m,
                    "fs_hz": spec.fs_hz,
                    "units": spec.units,
                    "channel": spec.channel,
                    # content hashes are recorded by the jobs that read the files (and in
                    # provenance): a manifest record must not go stale when an export changes
                    "files": [{"name": f.name, "path": f.path, "status": f.status, "reason": f.reason,
                               "drop_height_m": spec.drop_height_m if f.drop_height_m is None else f.drop_height_m}
                              for f in spec.files],
                }
                for pos, spec in sorted(self.positions.items())
            },
        }


def sha256_file(path: str | Path, chunk: int = 1 << 20) -> str:
    """SHA-256 of a file, read in chunks."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        while block := fh.read(chunk):
            h.update(block)
    return h.hexdigest()


def os_reason(exc: BaseException) -> str:
    """One safe line for an OS-level failure (symlink loop, permission, bad name)."""
    if isinstance(exc, RuntimeError) and "loop" in str(exc).lower() or getattr(exc, "errno", None) == 40:
        return "symlink loop"
    if isinstance(exc, OSError) and exc.strerror:
        return console_safe(exc.strerror)
    return console_safe(f"{type(exc).__name__}: {exc}")[:200]


def _check_file(supplier_dir: Path, position: str, name: str, max_bytes: int, seen: dict) -> ExportFile:
    def refuse(reason, path=""):
        return ExportFile(position, shown, path, "rejected", reason)

    shown = console_safe(name)
    found = text_flags(name)
    if found:
        return refuse(f"file name holds {' and '.join(_HIDDEN_WORDS[f] for f in found)}, shown escaped")
    pure = PurePosixPath(name)
    if "\\" in name or pure.is_absolute() or re.match(r"^[A-Za-z]:", name):
        return refuse("absolute paths are not allowed; name files relative to the supplier folder")
    if any(part in ("..", "") for part in name.split("/")) or name.startswith("./"):
        return refuse("'..' and empty path parts are not allowed")
    candidate = supplier_dir / pure
    rel = candidate.as_posix()
    try:
        if not candidate.resolve().is_relative_to(supplier_dir.resolve()):
            return refuse("symlink leads outside the supplier folder", rel)
        if candidate.is_symlink() and not os.path.exists(candidate):
            candidate.resolve(strict=True)  # raises for a loop; else the link leads nowhere
        if not candidate.exists():
            return refuse("file not found", rel)
        if not candidate.is_file():
            return refuse("not a regular file", rel)
        size = candidate.stat().st_size
        if size > max_bytes:
            return refuse(f"file is {size / 2**20:.1f} MiB, above the {max_bytes / 2**20:.0f} MiB cap (max_file_mb)",
                          rel)
        digest = sha256_file(candidate)
    except (OSError, RuntimeError, ValueError) as exc:
        return refuse(f"cannot be read: {os_reason(exc)}", rel)
    if digest in seen:
        return ExportFile(position, name, rel, "rejected", f"duplicate of {seen[digest]} (same content)",
                          digest, size)
    seen[digest] = rel
    return ExportFile(position, name, rel, "accepted", "", digest, size)


_HIDDEN_WORDS = {"bidi": "bidirectional control characters", "invisible": "zero-width characters",
                 "control": "control characters"}


def _path_of(path: list) -> str:
    return ".".join(str(p) for p in path) or "(top level)"


def _check_numbers(source: str, data, path: list) -> None:
    """Refuse NaN and infinities anywhere (JSON Schema bounds let NaN through: NaN < x is false)."""
    if isinstance(data, dict):
        for key, value in data.items():
            _check_numbers(source, value, path + [key])
    elif isinstance(data, list):
        for i, value in enumerate(data):
            _check_numbers(source, value, path + [i])
    elif isinstance(data, float) and not math.isfinite(data):
        raise InputError(source, _path_of(path), f"{data!r} is not a finite number (NaN and infinities are refused)")


def _text_flags(data: dict) -> tuple:
    flags = []
    texts = [(f, data.get(f)) for f in TEXT_FIELDS]
    for pos, p in sorted(data["positions"].items()):
        texts += [(f"positions.{pos}.{f}", p.get(f)) for f in ("model", "size")]
    for fieldname, value in texts:
        if isinstance(value, str) and (found := text_flags(value)):
            words = " and ".join(_HIDDEN_WORDS[f] for f in found)
            flags.append({"field": fieldname, "code": "hidden_characters",
                          "message": f"{fieldname} holds {words} (shown as <U+XXXX>): {console_safe(value)[:120]}"})
    return tuple(flags)


def load_manifest(supplier_dir: str | Path, schema_path: str | Path, *, max_file_bytes: int = 64 * 2**20) -> Manifest:
    """Load and validate ``<supplier_dir>/supplier.yaml``.

    Parameters
    ----------
    supplier_dir : path
        The supplier's folder; its name is the supplier id.
    schema_path : path
        ``workflow/schemas/supplier.schema.yaml``.
    max_file_bytes : int
        Export files larger than this are rejected (the manifest itself is capped at 256 KiB).

    Raises
    ------
    InputError
        The manifest is missing, too large, not UTF-8, not safe YAML, or fails the schema. File-level
        problems do not raise: they are returned as rejected :class:`ExportFile` entries.
    """
    supplier_dir = Path(supplier_dir)
    path = supplier_dir / MANIFEST_NAME
    source = path.as_posix()
    if not SLUG_RE.match(supplier_dir.name):
        raise InputError(console_safe(supplier_dir.as_posix()), "supplier id", "not a safe slug")
    try:
        if path.is_symlink() and not os.path.exists(path):
            path.resolve(strict=True)  # a loop raises; a dangling link is "not found" below
        if not path.is_file():
            raise InputError(source, "supplier.yaml", "manifest not found")
        if path.is_symlink() and not path.resolve().is_relative_to(supplier_dir.resolve()):
            raise InputError(source, "supplier.yaml", "manifest is a symlink leading outside the supplier folder")
        if path.stat().st_size > MAX_MANIFEST_BYTES:
            raise InputError(source, "supplier.yaml", f"manifest larger than {MAX_MANIFEST_BYTES // 1024} KiB")
        raw = path.read_bytes()
    except (OSError, RuntimeError, ValueError) as exc:
        if isinstance(exc, InputError):
            raise
        raise InputError(source, "supplier.yaml", f"cannot be read: {os_reason(exc)}") from None
    data = load_plain_yaml(source, raw)
    if not isinstance(data, dict):
        raise InputError(source, "supplier.yaml", "expected a mapping of manifest fields")
    _check_numbers(source, data, [])
    if isinstance(data.get("test_date"), (dt.date, dt.datetime)):  # YAML reads an unquoted date as one
        data["test_date"] = data["test_date"].isoformat()
    errors = sorted(schema_validator(schema_path).iter_errors(data),
                    key=lambda e: (list(map(str, e.absolute_path)), e.message))
    if errors:
        err = errors[0]
        message = console_safe(err.message)
        message = message if len(message) <= 160 else message[:157] + "..."
        raise InputError(source, _path_of(list(err.absolute_path)), message)
    for fieldname, value in [("manufacturer", data["manufacturer"])] + [
            (f"positions.{pos}.{f}", p[f]) for pos, p in sorted(data["positions"].items()) for f in ("model", "size")]:
        if not normalise_name(value):
            raise InputError(source, fieldname, "is blank (white space or invisible characters only)")

    test_date = ""
    if "test_date" in data:
        try:
            test_date = parse_iso_date(data["test_date"]).isoformat()
        except ValueError as exc:
            raise InputError(source, "test_date", console_safe(exc)) from None

    seen: dict[str, str] = {}
    positions = {}
    for pos in POSITIONS:
        if pos not in data["positions"]:
            continue
        p = data["positions"][pos]
        files = tuple(
            _check_file(supplier_dir, pos, entry, max_file_bytes, seen) if isinstance(entry, str)
            else dataclasses.replace(_check_file(supplier_dir, pos, entry["file"], max_file_bytes, seen),
                                     drop_height_m=float(entry["drop_height_m"]) if "drop_height_m" in entry
                                     else None)
            for entry in p["files"])
        positions[pos] = PositionSpec(
            position=pos,
            model=visible(p["model"]),
            size=visible(p["size"]),
            diameter_m=float(p["diameter_m"]) if "diameter_m" in p else None,
            mass_kg=float(p["mass_kg"]),
            drop_height_m=float(p["drop_height_m"]),
            fs_hz=float(p["fs_hz"]) if "fs_hz" in p else None,
            units=p.get("units"),
            files=files,
            channel=p.get("channel"),
        )
    return Manifest(
        supplier=supplier_dir.name,
        path=source,
        sha256=hashlib.sha256(raw).hexdigest(),
        manufacturer=visible(data["manufacturer"]),
        contact=visible(data.get("contact", "")),
        notes=visible(data.get("notes", "")),
        positions=positions,
        manufacturer_key=normalise_name(data["manufacturer"]),
        text_flags=_text_flags(data),
        test_date=test_date,
    )


def try_load_manifest(supplier_dir: str | Path, schema_path: str | Path, *,
                      max_file_bytes: int = 64 * 2**20) -> Manifest | InputError:
    """:func:`load_manifest` that never raises: any failure is returned as an :class:`InputError`.

    Manifests are read while the workflow is built, so an exception of any kind escaping here would
    stop every supplier's run; a failure the checks above did not foresee becomes this supplier's
    rejection, naming the exception.
    """
    supplier_dir = Path(supplier_dir)
    try:
        return load_manifest(supplier_dir, schema_path, max_file_bytes=max_file_bytes)
    except InputError as exc:
        return exc
    except RecursionError:
        return InputError((supplier_dir / MANIFEST_NAME).as_posix(), "YAML", "nested too deeply")
    except Exception as exc:  # noqa: BLE001 - one supplier's folder must never stop the others
        return InputError((supplier_dir / MANIFEST_NAME).as_posix(), "supplier.yaml",
                          f"could not be read ({console_safe(type(exc).__name__)}: {console_safe(exc)[:200]})")


def manifest_record(supplier_dir: str | Path, schema_path: str | Path, *, max_file_bytes: int) -> dict:
    """The ``results/manifests/<supplier>.json`` record: the manifest, or why it was rejected."""
    supplier_dir = Path(supplier_dir)
    m = try_load_manifest(supplier_dir, schema_path, max_file_bytes=max_file_bytes)
    if not isinstance(m, InputError):
        return m.to_dict()
    return {"supplier": supplier_dir.name, "status": "rejected", "reason": str(m),
            "manifest_path": (supplier_dir / MANIFEST_NAME).as_posix(), "manufacturer": "",
            "manufacturer_key": "", "text_flags": [], "contact": "", "notes": "", "test_date": "",
            "positions": {}}
