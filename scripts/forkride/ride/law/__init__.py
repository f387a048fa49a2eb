"""The half-car on push-only tires of any contact law (progressive tires).

- :mod:`forkride.ride.law.integrator`  the ranking's integrator (exponential trapezoidal rule, vectorised
  over runs): :func:`simulate_runs_law` -> :class:`forkride.ride.response.TrackResponse`
- :mod:`forkride.ride.law.substep`  one substep of it: the substep's matrices, the tires' force, the
  equivalent linear force where a tire touches or lifts off
- :mod:`forkride.ride.law.reference`  the same model by ``scipy.integrate.solve_ivp`` with contact
  events, for checks (not imported here: import it as ``from forkride.ride.law import reference``)

The modules of this package import one another by their module path, never this package.
"""

from forkride.ride.law.integrator import SUBSTEPS, law_arrays, linear_parts, simulate_runs_law, tangent_params

__all__ = ["simulate_runs_law", "SUBSTEPS", "law_arrays", "linear_parts", "tangent_params"]
