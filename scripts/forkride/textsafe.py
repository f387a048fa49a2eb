"""Text from outside the company made safe for terminals, logs, the PDF and comparisons.

Supplier names, notes and file names are shown to people. Three kinds of character do harm there:

- control characters (C0 ``U+0000-001F``, DEL, C1 ``U+0080-009F``; ESC starts ANSI sequences that
  recolour, move or clear a terminal): :func:`console_safe` escapes them for console and log lines;
- bidirectional controls (``U+202A-202E``, ``U+2066-2069``, LRM/RLM/ALM) and zero-width or invisible
  characters (``U+200B-200D``, ``U+2060``, BOM, soft hyphen, ...): they reverse or hide text without
  showing themselves. :func:`visible` replaces each by a visible ``<U+XXXX>``;
- look-alike spellings of one name (compatibility forms, full-width letters, non-breaking or doubled
  spaces, case): :func:`normalise_name` gives the form two names are compared in.

:func:`text_flags` says which of these a supplier text holds, so the caller can flag it.

Examples
--------
>>> console_safe("a\\x1b[31mred\\nline")
'a\\\\x1b[31mred\\\\nline'
>>> visible("Tyres\\u202eoC")
'Tyres<U+202E>oC'
>>> normalise_name("  SoftGrip\\u200b  Elastomers ") == normalise_name("softgrip elastomers")
True
"""

from __future__ import annotations

import re
import unicodedata

__all__ = ["BIDI_CONTROLS", "INVISIBLE", "console_safe", "has_control", "normalise_name", "text_flags",
           "visible"]

#: Bidirectional embedding, override and isolate controls and the directional marks.
BIDI_CONTROLS = frozenset("\u202a\u202b\u202c\u202d\u202e\u2066\u2067\u2068\u2069\u200e\u200f\u061c")
#: Zero-width and invisible formatting characters (besides the bidi controls).
INVISIBLE = frozenset("\u200b\u200c\u200d\u2060\u2061\u2062\u2063\u2064\ufeff\u00ad\u180e\u034f\u115f"
                      "\u1160\u3164\uffa0")
_CONTROL_RE = re.compile(r"[\x00-\x1f\x7f-\x9f]")
_HIDDEN_RE = re.compile("[" + "".join(sorted(BIDI_CONTROLS | INVISIBLE)) + "]")
_ESCAPES = {"\n": "\\n", "\r": "\\r", "\t": "\\t"}


def has_control(s: str) -> bool:
    """True if ``s`` holds a C0 or C1 control character, DEL or NUL."""
    return bool(_CONTROL_RE.search(s))


def console_safe(s) -> str:
    """``s`` for one console or log line: control characters (C0, DEL, C1, ESC) escaped.

    ``\\n``, ``\\r`` and ``\\t`` become those two-character escapes, every other control ``\\xNN``;
    bidi controls and zero-width characters are shown as ``<U+XXXX>`` (:func:`visible`). The result
    holds no line break and nothing a terminal interprets.
    """
    s = str(s)
    s = _CONTROL_RE.sub(lambda m: _ESCAPES.get(m.group(), f"\\x{ord(m.group()):02x}"), s)
    return visible(s)


def visible(s) -> str:
    """``s`` with every bidi control and zero-width character replaced by a visible ``<U+XXXX>``."""
    return _HIDDEN_RE.sub(lambda m: f"<U+{ord(m.group()):04X}>", str(s))


def text_flags(s: str) -> list[str]:
    """Which kinds of hidden character ``s`` holds: a subset of ``["bidi", "invisible", "control"]``."""
    found = []
    if any(ch in BIDI_CONTROLS for ch in s):
        found.append("bidi")
    if any(ch in INVISIBLE for ch in s):
        found.append("invisible")
    if has_control(s):
        found.append("control")
    return found


def normalise_name(s) -> str:
    """The form in which two names are compared: NFKC, hidden characters removed, case folded,
    every run of white space (including non-breaking spaces) one space, trimmed."""
    s = unicodedata.normalize("NFKC", str(s))
    s = _HIDDEN_RE.sub("", s)
    s = _CONTROL_RE.sub(" ", s)
    return " ".join(s.casefold().split())
