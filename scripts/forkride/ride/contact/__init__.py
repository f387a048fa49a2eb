"""The exact piecewise-linear solver for tires that can only push (linear Kelvin-Voigt tires, batched).

- :mod:`forkride.ride.contact.solver`  the model and the scheme: :class:`ContactModel`,
  :func:`from_halfcar`, :func:`simulate` -> :class:`ContactResponse`
- :mod:`forkride.ride.contact.chunk`   the speculative propagation of a chunk of samples
- :mod:`forkride.ride.contact.events`  the configurations' matrices and the exact event-locating step
- :mod:`forkride.ride.contact.free`    the free decay of runs proven in contact, in closed form
- :mod:`forkride.ride.contact.rounds`  the rounds of one chunk
- :mod:`forkride.ride.contact.runs`    runs of the half-car over the ranking's test track
  (:func:`simulate_runs` -> :class:`forkride.ride.response.TrackResponse`)

The modules of this package import one another by their module path, never this package.
"""

from forkride.ride.contact.runs import simulate_runs
from forkride.ride.contact.solver import ContactModel, ContactResponse, from_halfcar, simulate

__all__ = ["ContactModel", "ContactResponse", "from_halfcar", "simulate", "simulate_runs"]
