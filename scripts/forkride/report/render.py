"""The PDF comparison report: result files in, one reproducible, self-contained PDF out.

:func:`build_context` reads only the pipeline's result files (listed in docs/outputs.md)
and turns them into plain data for the template; :func:`render_report` renders
``workflow/templates/report.html.j2`` + ``report.css`` with WeasyPrint.

Safety: supplier text (manufacturer, notes, model names, file names, reasons) reaches the page
only through jinja2 autoescaping, never into a ``style`` attribute or a URL. The only URLs in the
document are the result figures, and the fetcher of :func:`make_url_fetcher` serves nothing else: no
network, no ``data:``, no file outside the run's results and figures folders (symlinks are
resolved before the check).

Reproducibility: the PDF is dated by the run (the day it is rendered) unless ``SOURCE_DATE_EPOCH``
(argument, environment, or the run's provenance record) fixes the date; its file identifier comes
from the document content; the figures are deterministic SVG (:mod:`forkride.report.figures`). Two
renders of the same results with ``SOURCE_DATE_EPOCH`` set are byte-identical.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

import jinja2

from forkride.pipeline.jsonio import atomic_write_bytes
from forkride.report.context import (CASE_METRICS, COMPARISON_COLUMNS, METHOD_LABELS, METHODS, REFERENCE,  # noqa: F401
                                     build_context)
from forkride.report.fetcher import FIGURE_SUFFIXES, make_url_fetcher  # noqa: F401
from forkride.report.filters import (_is_num, basename, fmt_ci, fmt_date, fmt_hours, fmt_num, fmt_pct,  # noqa: F401
                                     fmt_scaled)

TEMPLATE_NAME = "report.html.j2"
STYLESHEET_NAME = "report.css"


def _environment(template_dir: Path) -> jinja2.Environment:
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(template_dir)), autoescape=True,
                             undefined=jinja2.ChainableUndefined, trim_blocks=True, lstrip_blocks=True)
    env.filters.update(num=fmt_num, scaled=fmt_scaled, pct=fmt_pct, hours=fmt_hours, ci=fmt_ci,
                       basename=basename)
    env.tests["number"] = _is_num
    return env


def render_html(context: dict, template_dir) -> str:
    """The report as an HTML string (autoescaped), from the templates in ``template_dir``."""
    env = _environment(Path(template_dir))
    return env.get_template(TEMPLATE_NAME).render(**context)


def render_report(results_dir, config, out_pdf, *, figures_dir=None, source_date_epoch=None,
                  template_dir, url_fetcher=None) -> Path:
    """Render the comparison report of one run to ``out_pdf``.

    Parameters
    ----------
    results_dir : the run's ``results/`` folder (the only data read).
    config : the run's :class:`forkride.study.Study` (or the validated config.yaml mapping).
    out_pdf : output path; written through a temporary file and a rename.
    figures_dir : the comparison figures (default ``results_dir/figures``).
    source_date_epoch : seconds since 1970 for the report's date and PDF metadata; default the
        ``SOURCE_DATE_EPOCH`` environment variable, then the one the run's provenance recorded,
        then the date of the render (:func:`forkride.pipeline.dates.report_epoch`).
    template_dir : folder of ``report.html.j2`` and ``report.css`` (the workflow's ``workflow/templates``).
    url_fetcher : a fetcher from :func:`make_url_fetcher` (default: one limited to the results and
        figures folders).
    """
    import weasyprint

    results = Path(results_dir).resolve()
    figures = Path(figures_dir).resolve() if figures_dir is not None else results / "figures"
    template_dir = Path(template_dir)
    context = build_context(results, config, figures_dir=figures, source_date_epoch=source_date_epoch)
    html = render_html(context, template_dir)
    fetcher = url_fetcher or make_url_fetcher([results, figures])
    css = weasyprint.CSS(string=(template_dir / STYLESHEET_NAME).read_text(encoding="utf-8"),
                         url_fetcher=fetcher)
    document = weasyprint.HTML(string=html, base_url=results.as_uri() + "/", url_fetcher=fetcher)
    identifier = hashlib.sha256(html.encode("utf-8")).hexdigest()[:32].encode("ascii")
    # The font subsetter stamps each embedded font with "now" unless SOURCE_DATE_EPOCH is set:
    # pin it for the duration of the render to the report's date.
    saved = os.environ.get("SOURCE_DATE_EPOCH")
    os.environ["SOURCE_DATE_EPOCH"] = str(context["source_date_epoch"])
    try:
        pdf = document.write_pdf(stylesheets=[css], pdf_identifier=identifier, uncompressed_pdf=False)
    finally:
        if saved is None:
            del os.environ["SOURCE_DATE_EPOCH"]
        else:
            os.environ["SOURCE_DATE_EPOCH"] = saved
    out = Path(out_pdf)
    atomic_write_bytes(out, pdf)
    return out
