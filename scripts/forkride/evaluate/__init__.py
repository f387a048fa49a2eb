"""Evaluation of acceleration histories: ISO 2631-1 metrics and spectra.

- :mod:`forkride.evaluate.iso2631`  weightings, a_w, MTVV, VDV, comfort, EU 2002/44/EC exposure
- :mod:`forkride.evaluate.spectra`  amplitude spectra, PSD, one-third-octave bands
- :mod:`forkride.evaluate.ride`     a ride response -> tables, spectra and metrics (paper model)
- :mod:`forkride.evaluate.batch`    ISO 2631-1 metrics of many records over their own windows
- :mod:`forkride.evaluate.exposure` a shift of tasks (one axis or x, y, z): daily A(8), EU exposure points
"""
