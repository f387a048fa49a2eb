"""The PDF report: figures (:mod:`forkride.report.figures`) and rendering (:mod:`forkride.report.render`)."""
