"""Responses of the discrete model ``z_{k+1} = A_d z_k + B_d u_k + b`` that the LPs use.

Propagation, powers of ``A_d`` applied to a vector, the final state as a
function of the inputs, and the test of which final conditions the others
imply.
"""

import numpy as np

__all__ = ["propagate", "impulse_responses", "condensed_final_response", "implied_rows",
           "DERIVATIVE_STEP"]

#: relative step in t_f of the forward difference that gives ``dphi/dt_f`` from the rows
#: (both LP forms: the banded LP's matrices, the condensed LP's row activities)
DERIVATIVE_STEP = 1e-7


def impulse_responses(A, v, count):
    """Rows ``v, A v, A^2 v, ...`` (``count`` of them), by repeated squaring.

    Parameters
    ----------
    A : ndarray, shape (n, n)
    v : ndarray, shape (n,)
    count : int

    Returns
    -------
    ndarray, shape (count, n)

    Examples
    --------
    >>> import numpy as np
    >>> impulse_responses(np.array([[1.0, 1.0], [0.0, 1.0]]), np.array([0.0, 1.0]), 3)
    array([[0., 1.],
           [1., 1.],
           [2., 1.]])
    """
    out = np.empty((count, v.size))
    if count == 0:
        return out
    out[0] = v
    filled, power = 1, np.asarray(A, float)
    while filled < count:  # rows filled..2 filled - 1 are A^filled times rows 0..filled - 1
        take = min(filled, count - filled)
        out[filled:filled + take] = out[:take] @ power.T
        power = power @ power
        filled += take
    return out


def implied_rows(G, offsets, candidates, rtol=1e-8):
    """Final conditions that the others imply (dependent and consistent rows).

    The final conditions are ``G[i] @ u + offsets[i, 0] = alpha offsets[i, 1]``
    for every ``alpha``.  A candidate row is implied when it is a combination
    of the rows kept before it, constants included (to ``rtol`` of the
    largest row).  For example the centre-of-mass velocity sensitivity to a
    mass vanishes with the final momentum, and the rigid-body sensitivity to
    a spring is identically zero (the redundancy of Eqs. 19-20).  Dependent
    rows with inconsistent constants are kept: the LP then reports the
    target unreachable.

    Parameters
    ----------
    G : ndarray, shape (m, N)
        Rows of the final conditions over the inputs.
    offsets : ndarray, shape (m, 2)
        Their constant and ``alpha`` coefficients.
    candidates : ndarray of bool, shape (m,)
        Rows that may be dropped (the others are always kept).
    rtol : float
        Relative tolerance of the dependence test.

    Returns
    -------
    ndarray of bool
        True for the rows to drop.

    Examples
    --------
    >>> import numpy as np
    >>> G = np.array([[1.0, 0.0], [0.0, 1.0], [2.0, 2.0]])
    >>> implied_rows(G, np.zeros((3, 2)), np.array([False, False, True]))
    array([False, False,  True])
    """
    M = np.hstack([G, offsets])
    scale = max(np.abs(M).max(), np.finfo(float).tiny)
    drop = np.zeros(G.shape[0], dtype=bool)
    order = np.r_[np.flatnonzero(~candidates), np.flatnonzero(candidates)]
    for pos, i in enumerate(order):
        if not candidates[i]:
            continue
        kept = [j for j in order[:pos] if not drop[j]]
        if kept:
            basis = M[kept].T
            w = np.linalg.lstsq(basis, M[i], rcond=None)[0]
            residual = M[i] - basis @ w
        else:
            residual = M[i]
        drop[i] = np.abs(residual).max() <= rtol * scale
    return drop


def condensed_final_response(Ad, Bd, bias, z0, N, rows):
    """Final value of selected states as a linear function of the inputs.

    For ``z_{k+1} = Ad z_k + Bd u_k + bias`` from ``z0``, the states ``rows``
    at step ``N`` are ``G @ u + h`` with ``G[:, k] = E Ad^(N-1-k) Bd`` and
    ``h = E (Ad^N z0 + sum_k Ad^(N-1-k) bias)``, ``E`` the row selection.

    Parameters
    ----------
    Ad, Bd, bias, z0 : ndarray
        Discrete model (``Bd`` and ``bias`` of shape ``(n,)``) and initial state.
    N : int
        Number of steps.
    rows : ndarray of int
        Selected states.

    Returns
    -------
    G : ndarray, shape (len(rows), N)
    h : ndarray, shape (len(rows),)

    Examples
    --------
    >>> import numpy as np
    >>> G, h = condensed_final_response(np.eye(1), np.ones(1), np.zeros(1), np.zeros(1), 3, [0])
    >>> G, h
    (array([[1., 1., 1.]]), array([0.]))
    """
    n = Ad.shape[0]
    # E Ad^j for j = q B + i from powers Ad^i (i < B) and E Ad^(q B): about 2 sqrt(N)
    # small matrix products instead of N
    B = max(1, min(N, int(np.sqrt(N))))
    powers = np.empty((B, n, n))
    powers[0] = np.eye(n)
    for i in range(1, B):
        powers[i] = powers[i - 1] @ Ad
    step = powers[-1] @ Ad
    blocks = np.empty((N // B + 1, len(rows), n))
    blocks[0] = np.eye(n)[np.asarray(rows)]
    for q in range(1, blocks.shape[0]):
        blocks[q] = blocks[q - 1] @ step
    ends = np.einsum("qrn,in->qir", blocks, powers @ Bd).reshape(-1, len(rows))[:N]
    drift = np.einsum("qrn,in->qir", blocks, powers @ bias).reshape(-1, len(rows))[:N]
    G = ends[::-1].T  # column k holds E Ad^(N-1-k) Bd
    final = blocks[N // B] @ powers[N % B] @ z0
    return np.ascontiguousarray(G), drift.sum(axis=0) + final


def propagate(Ad, Bd, bias, z0, u):
    """States ``z_0..z_N`` of ``z_{k+1} = Ad z_k + Bd u_k + bias``.

    Examples
    --------
    >>> import numpy as np
    >>> propagate(np.eye(1), np.ones(1), np.zeros(1), np.zeros(1), [1.0, 2.0])
    array([[0., 1., 3.]])
    """
    z = np.empty((Ad.shape[0], len(u) + 1))
    z[:, 0] = z0
    for k, uk in enumerate(u):
        z[:, k + 1] = Ad @ z[:, k] + Bd * uk + bias
    return z
