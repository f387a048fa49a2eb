"""The mount fit's choice between ends and its test of a held parameter (forkride.truck.localfit), on local
models built by hand."""

import math

import numpy as np
import pytest

from forkride.truck import localfit
from forkride.truck.localfit import LOG_ENERGY_FLOOR, LocalModel

RIDES, BANDS = 5, 20


def _local(r0, var=0.0, jac=None, centre=(0.0,)):
    centre = np.asarray(centre, dtype=float)
    r0 = np.asarray(r0, dtype=float) * np.ones((RIDES, BANDS))
    jac = np.zeros((RIDES, BANDS, centre.size)) if jac is None else np.asarray(jac, dtype=float)
    return LocalModel(centre=centre, r0=r0, jac=jac, var=np.asarray(var, dtype=float) * np.ones((RIDES, BANDS)),
                      half=np.full(centre.size, 0.1))


def test_an_end_is_costed_by_its_plane_over_every_ride_but_the_worst():
    # residual 0.1 in every band of every ride, no chaos: each ride's chi-square is BANDS (0.1 / floor)^2
    per_ride = BANDS * (0.1 / LOG_ENERGY_FLOOR) ** 2
    flat = _local(0.1)
    # the same, with one ride that no truck meets (residual 3 in every band)
    r0 = np.full((RIDES, BANDS), 0.1)
    r0[2] = 3.0
    one_bad = _local(r0)
    # a plane with a slope: its value at the end, not at its centre, is costed
    sloped = _local(0.0, jac=np.full((RIDES, BANDS, 1), 1.0))
    costs, tol = localfit.end_costs([flat, one_bad, sloped], [np.zeros(1), np.zeros(1), np.array([0.1])])
    assert costs[0] == pytest.approx((RIDES - 1) * per_ride)
    assert costs[1] == pytest.approx((RIDES - 1) * per_ride)   # the worst ride left out
    assert costs[2] == pytest.approx((RIDES - 1) * per_ride)
    # a chi-square of (rides - 1) x bands degrees of freedom scatters by sqrt(2 dof)
    assert tol == pytest.approx(math.sqrt(2 * (RIDES - 1) * BANDS))


def test_an_end_does_not_excuse_its_misfit_by_its_own_chaos():
    # end A misses by 0.3 where its own design scattered by 0.3 (a chaotic region); end B misses by 0.1 and
    # its design hardly scattered: in pooled variances B fits better, as its residuals are smaller
    a = _local(0.3, var=0.3 ** 2)
    b = _local(0.1, var=0.0)
    costs, _ = localfit.end_costs([a, b], [np.zeros(1), np.zeros(1)])
    pooled = (0.3 ** 2 + 0.0) / 2 + LOG_ENERGY_FLOOR ** 2
    assert costs[0] == pytest.approx((RIDES - 1) * BANDS * 0.3 ** 2 / pooled)
    assert costs[1] == pytest.approx((RIDES - 1) * BANDS * 0.1 ** 2 / pooled)
    assert costs[1] < costs[0]
    # by their own variances A would look the better: 0.97 per band against 4 (the floor alone)
    own_a = 0.3 ** 2 / (0.3 ** 2 + LOG_ENERGY_FLOOR ** 2)
    own_b = 0.1 ** 2 / LOG_ENERGY_FLOOR ** 2
    assert own_a < own_b


def test_a_held_parameter_is_rejected_only_beyond_the_chi_square_scatter():
    # the held fit's residuals grow by d in every band: its chi-square by (rides - 1) bands d^2 / floor^2
    free = _local(0.0)
    tol = math.sqrt(2 * (RIDES - 1) * BANDS)
    d_edge = LOG_ENERGY_FLOOR * math.sqrt(tol / ((RIDES - 1) * BANDS))
    assert localfit.rejected(free, np.zeros(1), _local(0.9 * d_edge), np.zeros(1)) is None
    worse = localfit.rejected(free, np.zeros(1), _local(1.1 * d_edge), np.zeros(1))
    assert worse is not None
    assert worse[0] == pytest.approx(1.21 * tol) and worse[1] == pytest.approx(tol)
