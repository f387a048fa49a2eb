"""forkride: riding comfort of solid-tired forklifts from drop-test exports.

Modules, one physical concept each:

- :mod:`forkride.readers`   accelerometer exports (delimited text, B&K PULSE ASCII, UFF 58/58b)
- :mod:`forkride.exports`   writers for the same formats (demo data, round-trip tests)
- :mod:`forkride.bounce`    drop-test physics and the record synthesiser (paper Eq. 1-3)
- :mod:`forkride.identify`  impact segmentation and tire identification (paper Eq. 4-7)
- :mod:`forkride.halfcar`   the 4-DOF half-car (paper Eq. 8-15, Table 3) and its exact solvers
- :mod:`forkride.road`      obstacle-track inputs (paper Eq. 16 and beyond)
- :mod:`forkride.spectra`   amplitude spectra, PSD, one-third-octave bands
- :mod:`forkride.iso2631`   ISO 2631-1 weightings and metrics, EU 2002/44/EC exposure
- :mod:`forkride.parametric` stiffness/damping sweeps and k x c comfort maps
"""

__version__ = "0.1.0"
