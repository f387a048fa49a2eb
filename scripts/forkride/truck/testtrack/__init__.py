"""A test-track ride simulator: the truth the truck calibration is tested against, and the demo truck.

Independent of the ranking model (:mod:`forkride.ride.contact`, :mod:`forkride.ride.law`): the
half-car of :func:`forkride.ride.halfcar.paper_matrices` (paper Eq. 8-15) on tires that can only push and
ride their force laws, with a suspension seat as a fifth degree of freedom, integrated by
``scipy.integrate.solve_ivp`` (DOP853, tight tolerances) with a terminal event at every contact switch,
as :func:`forkride.ride.law.reference.reference_run` does. Seconds per ride: for truths and the demo.

- :mod:`forkride.truck.testtrack.model`      the truck and its seat: the seat truths and the coupled
  half-car's matrices
- :mod:`forkride.truck.testtrack.ride`       one ride: the floor, the tires' laws, the integration
- :mod:`forkride.truck.testtrack.recording`  what the accelerometers record, and the truck folder written

The names of :data:`__all__` are imported from here (``from forkride.truck import testtrack``).
"""

from __future__ import annotations

from forkride.truck.testtrack.model import CoupledModel, SeatTruth, TwoStageSeatTruth, coupled_model
from forkride.truck.testtrack.recording import CHANNEL_NAMES, FORMATS, sensor_chain, write_truck_folder
from forkride.truck.testtrack.ride import simulate_test_ride, smooth_floor

__all__ = ["SeatTruth", "TwoStageSeatTruth", "CoupledModel", "coupled_model", "smooth_floor", "simulate_test_ride", "sensor_chain",
           "write_truck_folder", "CHANNEL_NAMES", "FORMATS"]
