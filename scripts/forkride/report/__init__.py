"""The PDF report: figures and rendering.

- :mod:`forkride.report.palette`           one colour per supplier, for the figures and the report's tables
- :mod:`forkride.report.style`             sizes, rc settings, saving, shared helpers of the figures
- :mod:`forkride.report.supplier_figures`  one supplier's bounce fits, ride time histories and spectra
- :mod:`forkride.report.figures`           comparison figures (spectra overlay, a_w, k x c maps, sweeps)
- :mod:`forkride.report.robust_figures`    the ranking model's figures (P(rank), a_w against speed)
- :mod:`forkride.report.context`           the template's context, from the files the rule declares
- :mod:`forkride.report.fetcher`, :mod:`forkride.report.filters`, :mod:`forkride.report.render`  the PDF
"""
