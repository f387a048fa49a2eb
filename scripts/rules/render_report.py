"""Rule report: render the PDF comparison report from the run's result files."""

import logging
import time
from pathlib import Path

from forkride.report import render
from forkride.pipeline.stages import configure_logging

configure_logging(snakemake.log[0])
log = logging.getLogger("forkride")
logging.getLogger("fontTools").setLevel(logging.WARNING)  # one line per subset table otherwise
results = Path(snakemake.input.comparison).parent
template_dir = Path(snakemake.input.template).parent
fetcher = render.make_url_fetcher([results])
start = time.perf_counter()
render.render_report(results, dict(snakemake.params.config), snakemake.output.pdf, template_dir=template_dir,
                     url_fetcher=fetcher)
log.info("rendered %s in %.1f s; %d resources fetched, %d refused", snakemake.output.pdf,
         time.perf_counter() - start, len(fetcher.requested), len(fetcher.refused))
for url in fetcher.refused:
    log.warning("refused to fetch %s", url[:200])
