"""The supplier data folder as a whole: which of its entries are supplier folders, and the lines that
fail a ``strict: true`` run.

Each supplier folder's own ``supplier.yaml`` is loaded by :mod:`forkride.pipeline.manifest`.
"""

from __future__ import annotations

import os
from pathlib import Path

from forkride.errors import InputError
from forkride.pipeline.manifest import SLUG_RE, os_reason
from forkride.textsafe import console_safe

__all__ = ["discover_suppliers", "strict_problems"]


def discover_suppliers(raw_root: str | Path) -> tuple[list[str], list[dict]]:
    """Supplier folders under ``raw_root``: the usable ids and every other entry with its reason.

    Returns
    -------
    ids : list of str
        Sorted folder names that are safe slugs (they may still have a bad manifest).
    refused : list of dict
        ``{"supplier", "item", "status", "reason"}`` for every other entry: ``rejected`` for folders
        whose name is not a safe slug, symlinks leading out of ``raw_root`` or to another supplier's
        folder and entries that cannot be examined; ``skipped`` for hidden entries and stray files.

    Raises
    ------
    InputError
        ``raw_root`` does not exist or is not a folder.
    """
    root = Path(raw_root)
    ids, refused = [], []
    if not root.is_dir():
        what = "does not exist" if not root.exists() else "is not a folder"
        raise InputError(console_safe(root.as_posix()), "raw_data", f"the supplier data folder {what}")
    try:
        root_real = root.resolve()
        entries = sorted(root.iterdir(), key=lambda p: p.name)
    except (OSError, RuntimeError) as exc:
        raise InputError(console_safe(root.as_posix()), "raw_data", f"cannot be listed: {os_reason(exc)}") from None
    for entry in entries:
        item = console_safe(f"{root.as_posix()}/{entry.name}")
        name = console_safe(entry.name)

        def note(reason, status="rejected"):
            refused.append({"supplier": name, "item": item, "status": status, "reason": reason})

        try:
            if entry.name.startswith("."):
                note("hidden entry skipped (names starting with '.' are not supplier folders)", "skipped")
                continue
            if entry.is_symlink() and not os.path.exists(entry):
                entry.resolve(strict=True)  # raises: a loop, or a link that leads nowhere
            if not entry.is_dir():
                kind = "symlink" if entry.is_symlink() else "file"
                note(f"{kind} skipped: not a supplier folder (suppliers are folders holding a supplier.yaml)",
                     "skipped")
                continue
            if not SLUG_RE.match(entry.name):
                note("supplier id is not a safe slug (lower-case letters, digits, '_' and '-', "
                     "starting with a letter or digit, at most 64 characters)")
                continue
            real = entry.resolve(strict=True)
            if not real.is_relative_to(root_real) or real == root_real:
                note("supplier folder is a symlink leading outside the data folder")
                continue
            if entry.is_symlink() or real != root_real / entry.name:
                other = real.relative_to(root_real).as_posix()
                note(f"supplier folder is a symlink to {console_safe(root.as_posix())}/{console_safe(other)}: "
                     "the same data, not an independent supplier")
                continue
        except (OSError, RuntimeError, ValueError) as exc:  # symlink loops, permissions, odd names
            note(f"cannot be examined: {os_reason(exc)}")
            continue
        ids.append(entry.name)
    return ids, refused


def strict_problems(refused_folders: list[dict], manifests: dict) -> list[str]:
    """One line per bad input that fails a ``strict: true`` run, each naming its supplier.

    Parameters
    ----------
    refused_folders : list of dict
        :func:`discover_suppliers`' refused entries (``skipped`` ones are not problems).
    manifests : dict
        supplier id -> :class:`~forkride.pipeline.manifest.Manifest` or the :class:`InputError` that rejected it.

    Returns
    -------
    list of str
        ``<item>: <field>: <reason>``: a folder by its path, a manifest by its path and the field
        at fault, a refused export by its manifest and entry (``positions.front.files[1]``) with
        its path, or its name as written and escaped where it has no path (a name holding control
        characters), so that a file name that cannot be shown still says whose it is.
    """
    lines = [f"{f['item']}: supplier folder: {f['reason']}" for f in refused_folders
             if f.get("status", "rejected") == "rejected"]
    for supplier, m in sorted(manifests.items()):
        if isinstance(m, InputError):
            lines.append(console_safe(str(m)))
            continue
        for pos, spec in sorted(m.positions.items()):
            for i, f in enumerate(spec.files):
                if f.status == "rejected":
                    shown = console_safe(f.path) if f.path else f"'{console_safe(f.name)}'"
                    lines.append(f"{console_safe(m.path)}: positions.{pos}.files[{i}] ({shown}): {f.reason}")
    return lines
