"""The report's URL fetcher: WeasyPrint may fetch the run's figure files and nothing else.

No network, no ``data:``, no file outside the given folders (symlinks are resolved before the check).
"""

from __future__ import annotations

import mimetypes
from pathlib import Path
from urllib.parse import unquote, urlsplit
from urllib.request import url2pathname

FIGURE_SUFFIXES = {".svg": "image/svg+xml", ".png": "image/png"}


def make_url_fetcher(roots):
    """A WeasyPrint URL fetcher that serves only figure files under ``roots``.

    Every request is recorded in ``.requested`` and every refusal in ``.refused`` (tests and the
    log use them). Refused: any scheme but ``file`` (so no network and no ``data:``), a host
    part, a path that does not resolve (after following symlinks) to an existing ``.svg`` or
    ``.png`` file inside one of ``roots``.
    """
    from weasyprint.urls import URLFetcher

    class ResultsOnlyFetcher(URLFetcher):
        def __init__(self, roots):
            super().__init__(timeout=1, allowed_protocols={"file"}, allow_redirects=False)
            self.roots = [Path(r).resolve() for r in roots]
            self.requested: list[str] = []
            self.refused: list[str] = []

        def allowed_path(self, url: str) -> Path | None:
            parts = urlsplit(url)
            if parts.scheme.lower() != "file" or parts.netloc not in ("", "localhost"):
                return None
            try:
                path = Path(url2pathname(unquote(parts.path))).resolve(strict=True)
            except (OSError, RuntimeError, ValueError):
                return None
            if path.suffix.lower() not in FIGURE_SUFFIXES or not path.is_file():
                return None
            if not any(path.is_relative_to(root) for root in self.roots):
                return None
            return path

        def fetch(self, url, headers=None):
            from weasyprint.urls import URLFetcherResponse

            self.requested.append(url)
            path = self.allowed_path(url)
            if path is None:
                self.refused.append(url)
                raise ValueError(f"refused by the report's URL fetcher: {url[:200]}")
            return URLFetcherResponse(path.as_uri(), body=path.read_bytes(),
                                      headers={"Content-Type": FIGURE_SUFFIXES[path.suffix.lower()]})

    return ResultsOnlyFetcher(roots)
