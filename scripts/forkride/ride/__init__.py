"""The ride model: the half-car (paper Eq. 8-15), its road inputs and exact solvers.

- :mod:`forkride.ride.halfcar`  the 4-DOF half-car and its rigid-mount limit
- :mod:`forkride.ride.road`     obstacle-track inputs (paper Eq. 16 and beyond)
- :mod:`forkride.ride.solvers`  exact linear solvers (harmonic, periodic steady state, from rest)
- :mod:`forkride.ride.paper`    the paper's model: one load case over the periodic track -> Response
- :mod:`forkride.ride.contact`  exact piecewise-linear solver for tires that can only push (batched)
- :mod:`forkride.ride.contact_chunk`   its speculative propagation of a chunk of samples
- :mod:`forkride.ride.contact_events`  its configurations' matrices and the exact event-locating step
- :mod:`forkride.ride.track`    the ranking model's finite test track (bars, ISO 8608 floor, geometry)
- :mod:`forkride.ride.track_ride`  runs of the half-car with push-only tires over that track
"""
