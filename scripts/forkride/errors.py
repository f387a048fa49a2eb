"""The one exception type for bad user input."""

from __future__ import annotations

from pathlib import Path


class InputError(ValueError):
    """Bad user input: names the file, the field and what is wrong, in one line.

    Parameters
    ----------
    source : str or Path
        The file (or manifest) the problem was found in.
    field : str
        The field, column, header key or quantity concerned.
    reason : str
        What is wrong, in words a test engineer can act on.
    """

    def __init__(self, source: str | Path, field: str, reason: str):
        self.source = str(source)
        self.field = str(field)
        self.reason = " ".join(str(reason).split())  # one line, always
        super().__init__(f"{self.source}: {self.field}: {self.reason}")
