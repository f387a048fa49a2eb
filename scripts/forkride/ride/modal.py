"""The half-car's modes and outputs: what a built :class:`forkride.ride.halfcar.Model` gives.

- :func:`state_matrices`: its first-order form ``s' = A s + B [r'; r]`` (paper Eq. 14);
- :func:`modes`: its damped modes from the eigenvalues of that state matrix (:class:`Mode`);
- :func:`outputs`: the physical outputs (accelerations, wheel motions, tire forces) of its physical
  motions and road input, on time series or phasors;
- :func:`point_harmonics`: the complex acceleration amplitudes of a body point from the harmonic solution.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from forkride.ride.halfcar import HalfCarParams, Model


def state_matrices(model: Model) -> tuple[np.ndarray, np.ndarray]:
    """``s' = A s + B [r'; r]`` with ``s = [q, q']`` (equivalent to Eq. 14 for the 4-DOF model)."""
    n = model.n
    Minv = np.linalg.inv(model.M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ model.K, -Minv @ model.C]])
    B = np.vstack([np.zeros((n, 4)), Minv @ model.b])
    return A, B


@dataclass(frozen=True)
class Mode:
    """One vibration mode: natural frequency, damping ratio, shape on ``[theta, x_b, x_wf, x_wr]``."""

    natural_frequency_hz: float
    damped_frequency_hz: float
    damping_ratio: float
    shape: tuple


def modes(model: Model) -> list[Mode]:
    """Damped modes of the model from the eigenvalues of its state matrix (Eq. 14).

    Returns the underdamped modes (one per complex-conjugate pair) sorted by natural frequency.
    Shapes are the displacement part of the eigenvector mapped to physical coordinates and scaled to
    unit largest component (complex, as a tuple of complex numbers).
    """
    A, _ = state_matrices(model)
    lam, V = np.linalg.eig(A)
    out = []
    for i in np.argsort(np.abs(lam)):
        if lam[i].imag <= 0:
            continue
        wn = abs(lam[i])
        shape = model.T @ V[: model.n, i]
        shape = shape / shape[np.argmax(np.abs(shape))]
        out.append(Mode(float(wn / (2 * np.pi)), float(lam[i].imag / (2 * np.pi)),
                        float(-lam[i].real / wn), tuple(complex(v) for v in shape)))
    return out


def outputs(p: HalfCarParams, x, xd, xdd, r, rd) -> dict:
    """Physical outputs from physical motions and road input (works on time series or phasors).

    Parameters
    ----------
    p : HalfCarParams
    x, xd, xdd : array_like, shape (4, ...)
        ``[theta, x_b, x_wf, x_wr]`` and its first two time derivatives.
    r, rd : array_like, shape (2, ...)
        Road displacement under the front and rear tire and its rate.

    Returns
    -------
    dict
        ``body_com_acc`` (m/s^2, Figs 8-9), ``seat_acc`` (m/s^2, vertical acceleration of the body point
        ``seat_offset_m`` behind the centre of mass, so pitch contributes), ``x_wf``, ``x_wr`` (m),
        ``tire_force_front``, ``tire_force_rear`` (N, dynamic part, compression positive:
        ``k_w (r - x_w) + c_w (r' - x_w')``).
    """
    d = p.seat_offset_m
    return {
        "body_com_acc": xdd[1],
        "seat_acc": xdd[1] + d * xdd[0],
        "x_wf": x[2],
        "x_wr": x[3],
        "tire_force_front": p.k_wf * (r[0] - x[2]) + p.c_wf * (rd[0] - xd[2]),
        "tire_force_rear": p.k_wr * (r[1] - x[3]) + p.c_wr * (rd[1] - xd[3]),
    }


def point_harmonics(model: Model, Q, omegas, offset_m: float) -> np.ndarray:
    """Complex acceleration amplitudes of the body point ``offset_m`` behind the centre of mass.

    ``Q`` (..., N, n) generalised amplitudes from :func:`forkride.ride.solvers.harmonic_solve`.
    """
    X = Q @ model.T.T  # (..., N, 4) physical
    return -(omegas**2) * (X[..., 1] + offset_m * X[..., 0])
