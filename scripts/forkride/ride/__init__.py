"""The ride model: the half-car (paper Eq. 8-15), its road inputs and exact solvers.

The truck and its inputs:

- :mod:`forkride.ride.halfcar`  the 4-DOF half-car and its rigid-mount limit
- :mod:`forkride.ride.modal`    its first-order form, damped modes and physical outputs
- :mod:`forkride.ride.road`     obstacle-track inputs (paper Eq. 16 and beyond)
- :mod:`forkride.ride.track`    the ranking model's finite test track (bars, ISO 8608 floor, geometry)

The paper's model (linear tires that stay on the floor, the periodic track):

- :mod:`forkride.ride.solvers`  exact linear solvers (harmonic, periodic steady state, from rest)
- :mod:`forkride.ride.paper`    one load case over the periodic track -> Response

The ranking model (tires that can only push, the finite track):

- :mod:`forkride.ride.contact`   the exact piecewise-linear solver for linear tires (a package)
- :mod:`forkride.ride.law`       the integrator for tires of any contact law, and its solve_ivp reference
  (a package)
- :mod:`forkride.ride.response`  :class:`~forkride.ride.response.TrackResponse`, what both return
- :mod:`forkride.ride.runs`      the ranking's batch of runs: linear tires to ``contact``, laws to ``law``

Imports run one way: ``runs`` -> ``law`` -> ``contact`` -> ``response``, ``track``, ``halfcar``; no module
imports one that imports it back (tests/test_imports.py).
"""
