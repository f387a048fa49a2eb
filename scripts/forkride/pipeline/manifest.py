"""Supplier folders and their ``supplier.yaml`` manifests, loaded defensively.

Supplier data comes from outside the company. Everything here refuses rather than guesses:
YAML is loaded safely (no custom tags, no duplicate keys), the manifest is validated against
``workflow/schemas/supplier.schema.yaml``, and file references must stay inside the supplier's own
folder (no ``..``, no absolute paths, no symlinks leading out). A problem with one export file
rejects that file only; a problem with the manifest rejects the supplier. Both are reported.
"""

from __future__ import annotations

import hashlib
import re
from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath

import yaml

from forkride.errors import InputError

#: Supplier ids become folder and file names: lower-case letters, digits, ``_`` and ``-``.
SLUG_RE = re.compile(r"^[a-z0-9][a-z0-9_-]{0,63}$")
MANIFEST_NAME = "supplier.yaml"
#: A manifest is a few hundred bytes; anything this large is not one.
MAX_MANIFEST_BYTES = 256 * 1024
POSITIONS = ("front", "rear")
_DEFAULT_DIAMETER_M = {"front": 0.640, "rear": 0.510}  # paper Table 1 wheel diameters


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


@dataclass(frozen=True)
class PositionSpec:
    position: str
    model: str
    size: str
    diameter_m: float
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
    manufacturer: str
    contact: str = ""
    notes: str = ""
    positions: dict = field(default_factory=dict)  # position -> PositionSpec

    def to_dict(self) -> dict:
        return {
            "supplier": self.supplier,
            "status": "accepted",
            "reason": "",
            "manifest_path": self.path,
            "manifest_sha256": self.sha256,
            "manufacturer": self.manufacturer,
            "contact": self.contact,
            "notes": self.notes,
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
                    "files": [{"name": f.name, "path": f.path, "status": f.status, "reason": f.reason}
                              for f in spec.files],
                }
                for pos, spec in sorted(self.positions.items())
            },
        }


class _UniqueKeyLoader(yaml.SafeLoader):
    """Safe loader that refuses duplicate mapping keys (PyYAML keeps the last one silently) and
    aliases (a manifest needs none, and nested aliases expand exponentially: "billion laughs")."""

    def compose_node(self, parent, index):
        if self.check_event(yaml.events.AliasEvent):
            mark = self.peek_event().start_mark
            raise yaml.composer.ComposerError(None, None, "YAML aliases (*name) are not allowed", mark)
        return super().compose_node(parent, index)


def _construct_mapping(loader, node, deep=False):
    keys = set()
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=deep)
        if key in keys:
            raise yaml.constructor.ConstructorError(
                None, None, f"duplicate key {key!r}", key_node.start_mark
            )
        keys.add(key)
    return yaml.SafeLoader.construct_mapping(loader, node, deep=deep)


_UniqueKeyLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)


def sha256_file(path: str | Path, chunk: int = 1 << 20) -> str:
    """SHA-256 of a file, read in chunks."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        while block := fh.read(chunk):
            h.update(block)
    return h.hexdigest()


def discover_suppliers(raw_root: str | Path) -> tuple[list[str], list[dict]]:
    """Supplier folders under ``raw_root``: the usable ids and the refused entries.

    Returns
    -------
    ids : list of str
        Sorted folder names that are safe slugs (they may still have a bad manifest).
    refused : list of dict
        ``{"supplier", "item", "reason"}`` for folders whose name is not a safe slug or that are
        symlinks leading out of ``raw_root``.
    """
    root = Path(raw_root)
    ids, refused = [], []
    if not root.is_dir():
        return ids, refused
    root_real = root.resolve()
    for entry in sorted(root.iterdir(), key=lambda p: p.name):
        if entry.name.startswith("."):
            continue
        if not entry.is_dir():
            continue
        item = f"{root.as_posix()}/{entry.name}"
        if not SLUG_RE.match(entry.name):
            refused.append({"supplier": entry.name, "item": item,
                            "reason": "supplier id is not a safe slug (lower-case letters, digits, '_' and '-', "
                                      "starting with a letter or digit, at most 64 characters)"})
            continue
        if not entry.resolve().is_relative_to(root_real) or entry.resolve() == root_real:
            refused.append({"supplier": entry.name, "item": item,
                            "reason": "supplier folder is a symlink leading outside the data folder"})
            continue
        ids.append(entry.name)
    return ids, refused


def _check_file(supplier_dir: Path, position: str, name: str, max_bytes: int, seen: dict) -> ExportFile:
    def refuse(reason, path=""):
        return ExportFile(position, name, path, "rejected", reason)

    pure = PurePosixPath(name)
    if "\\" in name or pure.is_absolute() or re.match(r"^[A-Za-z]:", name):
        return refuse("absolute paths are not allowed; name files relative to the supplier folder")
    if any(part in ("..", "") for part in name.split("/")) or name.startswith("./"):
        return refuse("'..' and empty path parts are not allowed")
    candidate = supplier_dir / pure
    rel = candidate.as_posix()
    if not candidate.resolve().is_relative_to(supplier_dir.resolve()):
        return refuse("symlink leads outside the supplier folder", rel)
    if not candidate.exists():
        return refuse("file not found", rel)
    if not candidate.is_file():
        return refuse("not a regular file", rel)
    size = candidate.stat().st_size
    if size > max_bytes:
        return refuse(f"file is {size / 2**20:.1f} MiB, above the {max_bytes / 2**20:.0f} MiB cap (max_file_mb)", rel)
    digest = sha256_file(candidate)
    if digest in seen:
        return ExportFile(position, name, rel, "rejected", f"duplicate of {seen[digest]} (same content)",
                          digest, size)
    seen[digest] = rel
    return ExportFile(position, name, rel, "accepted", "", digest, size)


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
        raise InputError(supplier_dir.as_posix(), "supplier id", "not a safe slug")
    if not path.is_file():
        raise InputError(source, "supplier.yaml", "manifest not found")
    if path.is_symlink() and not path.resolve().is_relative_to(supplier_dir.resolve()):
        raise InputError(source, "supplier.yaml", "manifest is a symlink leading outside the supplier folder")
    if path.stat().st_size > MAX_MANIFEST_BYTES:
        raise InputError(source, "supplier.yaml", f"manifest larger than {MAX_MANIFEST_BYTES // 1024} KiB")
    raw = path.read_bytes()
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(source, "encoding", f"not UTF-8 text (byte {exc.start})") from None
    try:
        data = yaml.load(text, Loader=_UniqueKeyLoader)  # noqa: S506 - a SafeLoader subclass
    except yaml.YAMLError as exc:
        problem = getattr(exc, "problem", None) or str(exc)
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}" if mark is not None else ""
        raise InputError(source, "YAML", f"{problem}{where} (only plain YAML is accepted)") from None
    if not isinstance(data, dict):
        raise InputError(source, "supplier.yaml", "expected a mapping of manifest fields")
    schema = yaml.safe_load(Path(schema_path).read_text(encoding="utf-8"))
    import jsonschema  # only the manifest job validates

    validator = jsonschema.Draft202012Validator(schema)
    errors = sorted(validator.iter_errors(data), key=lambda e: (list(e.absolute_path), e.message))
    if errors:
        err = errors[0]
        where = ".".join(str(p) for p in err.absolute_path) or "(top level)"
        message = err.message if len(err.message) <= 160 else err.message[:157] + "..."
        raise InputError(source, where, message)

    seen: dict[str, str] = {}
    positions = {}
    for pos in POSITIONS:
        if pos not in data["positions"]:
            continue
        p = data["positions"][pos]
        files = tuple(_check_file(supplier_dir, pos, name, max_file_bytes, seen) for name in p["files"])
        positions[pos] = PositionSpec(
            position=pos,
            model=p["model"],
            size=p["size"],
            diameter_m=float(p.get("diameter_m", _DEFAULT_DIAMETER_M[pos])),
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
        manufacturer=data["manufacturer"],
        contact=data.get("contact", ""),
        notes=data.get("notes", ""),
        positions=positions,
    )


def manifest_record(supplier_dir: str | Path, schema_path: str | Path, *, max_file_bytes: int) -> dict:
    """The ``results/manifests/<supplier>.json`` record: the manifest, or why it was rejected."""
    supplier_dir = Path(supplier_dir)
    try:
        return load_manifest(supplier_dir, schema_path, max_file_bytes=max_file_bytes).to_dict()
    except InputError as exc:
        return {"supplier": supplier_dir.name, "status": "rejected", "reason": str(exc),
                "manifest_path": (supplier_dir / MANIFEST_NAME).as_posix(), "manufacturer": "",
                "contact": "", "notes": "", "positions": {}}
