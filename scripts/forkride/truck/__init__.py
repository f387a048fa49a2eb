"""The truck stage: the truck's measured test-track rides, and the calibration of the half-car and its
seat on them (docs/truck.md).

- :mod:`forkride.truck.folder`    the truck folder: ``truck.yaml`` and the ride exports, read and validated
- :mod:`forkride.truck.foldercheck` what ``forkride check`` and the workflow report of a truck folder
- :mod:`forkride.truck.clipping`  the flat tops of an overloaded channel
- :mod:`forkride.truck.speed`     a ride's true speed and first touch from its bar hits
- :mod:`forkride.truck.corners`   the bar hits' detector: where the seat base's acceleration turns a corner
- :mod:`forkride.truck.calibrate` the calibration of the half-car and its seat on the rides
- :mod:`forkride.truck.rides`     the ride model and the rides placed against it, their a_w; one ride by itself
- :mod:`forkride.truck.record`    the calibration record's parameters, correlation and time series
- :mod:`forkride.truck.mountfit`  the calibration's mount fit: a local regression on the rides' band energies
- :mod:`forkride.truck.mountcov`  the mount fit's uncertainty: the parameters' covariance from four estimates
- :mod:`forkride.truck.profile`   the mount fit's profile: values a factor of two away that fit the rides as well
- :mod:`forkride.truck.signals`   the calibration's resampling, band-pass, band energies and a_w
- :mod:`forkride.truck.parameters` the calibration's parameters: names, half-car fields, units, the seat mass
- :mod:`forkride.truck.testtrack` a test-track ride simulator (solve_ivp, the seat coupled) for truths and the demo

Modules are imported from here by name (``from forkride.truck import folder``); nothing is imported
eagerly, so a job pays only for the modules it uses.
"""
