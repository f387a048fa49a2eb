"""forkride: riding comfort of solid-tired forklifts from drop-test exports.

Subpackages in the order the data flows, raw exports to the PDF:

- :mod:`forkride.exports`   readers (delimited text, B&K PULSE ASCII, UFF 58/58b) and writers of exports
- :mod:`forkride.identify`  drop-test physics, impact segmentation, the three identification methods
- :mod:`forkride.ride`      the 4-DOF half-car (paper Eq. 8-15), road and track inputs, exact solvers
- :mod:`forkride.evaluate`  ISO 2631-1 weightings and metrics, EU 2002/44/EC exposure, spectra
- :mod:`forkride.compare`   the comparison table and ranking, the parametric study and k x c maps
- :mod:`forkride.report`    figures and the rendered PDF
- :mod:`forkride.pipeline`  workflow glue: manifests, stages, quality, provenance, JSON I/O

Shared by all: :mod:`forkride.contracts` (the records the stages exchange), :mod:`forkride.study`
(the validated config.yaml as one typed object, a dataclass per section, each a
:class:`forkride.sections.Section`) and :mod:`forkride.errors` (the one exception type for bad input).
:mod:`forkride.cli` is the command line.
"""

__version__ = "0.1.0"
