"""The ride model: the half-car (paper Eq. 8-15), its road inputs and exact solvers.

- :mod:`forkride.ride.halfcar`  the 4-DOF half-car and its rigid-mount limit
- :mod:`forkride.ride.road`     obstacle-track inputs (paper Eq. 16 and beyond)
- :mod:`forkride.ride.solvers`  exact linear solvers (harmonic, periodic steady state, from rest)
- :mod:`forkride.ride.cases`    one load case over the track, and the paper's parametric study
"""
