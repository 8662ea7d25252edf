"""Final conditions in modal coordinates: a well-conditioned basis for high-order plants.

The final conditions of Eqs. (5)-(7) say ``z_N = z_f``: one row per scaled
state.  On a chain of many masses those rows are nearly dependent as
functions of the inputs (the response of the positions and velocities to the
input is a Krylov basis): the matrix of the final state against the inputs
has condition numbers of 1e7 (10 masses) to 1e9-1e10 (20 masses), and the
simplex's bases inherit them (a vertex solved again from its basis was seen
1e-3 outside the input bounds, which sent every grid to the banded
interior-point LP).  The same conditions written in the plant's modes,
each mode's row scaled by the largest response of that mode to the input,
have condition numbers of 5 to 20 on the same chains at final times from the
minimum to four times it, at every sample count (they are the plant's own
coordinates, not tuned to one ``t_f``; below the minimum time the response is
ill-conditioned in any coordinates).  The mix is used where it conditions the
response at least ``MIN_GAIN`` times better than the states (not on the
paper's two- and three-mass plants).

The rows are real: a complex pair of modes gives the real and the imaginary
part of its left eigenvector; a cluster of (nearly) repeated eigenvalues (the
rigid body's double zero, a sensitivity state's copy of its mode) gives a
basis of its left invariant subspace.  Any invertible mix of the conditions
is equivalent at ``sigma = 0``.  Every mixed row is scaled so that its
largest response to the input over the time scale equals the largest
scaled state's: the slack ``sigma`` is then the miss of each mode relative to
what the input does to it.  The condensed form keeps its knots in the same
coordinates (``ctrlfric._lp.condensed.CondensedLP``), so that no row
over a knot carries the mix's large entries.

A mode that no input within the bounds can move enough to matter (its reach
over ``t_f`` times its column of ``W^-1``, summed over such modes, at most
``NEGLIGIBLE_SHARE`` of the scaled final state) is left free
(:func:`negligible_modes`): its row is nearly zero and would only
ill-condition the bases that hold it.  The verification's propagation of the
input judges the final state as before.
"""

import numpy as np
import scipy.linalg as sl

from .responses import impulse_responses

__all__ = ["modal_rows", "negligible_modes", "NEGLIGIBLE_SHARE"]

#: eigenvalues closer than this (relative to the largest, in units of the time scale)
#: form one cluster, whose rows span its left invariant subspace
CLUSTER_RTOL = 1e-5
#: a mix whose own condition number exceeds this is not used (the identity is)
MAX_MIX_CONDITION = 1e15
#: the conditioning is measured over this many time scales (the minimum times of chains
#: of 2 to 50 masses lie between 1 and 4 rigid-body times; below the minimum time the
#: response is ill-conditioned in any coordinates); the rows are scaled over one
HORIZON = 4.0
#: a time scale that needs more samples than this to resolve the fastest mode (more than
#: 650 of its periods over the horizon) gets no mix
MAX_RESPONSE_SAMPLES = 4096
#: the mix is used only where it lowers the condition number of the response over the
#: time scale at least this many times
MIN_GAIN = 10.0
#: a mode whose largest response is below this fraction of the largest mode's is scaled
#: as if it were this large: its row's constants (the target's and the start's parts in
#: that mode) are differences of numbers 1/WEAKEST_MODE times larger, so their rounding
#: is 1e-16 / WEAKEST_MODE (a 30-mass chain's weakest mode is 1e-12 of its strongest: at
#: full scale the exact LP's slack came out anywhere from 3e-4 to 3e-3 at one t_f)
WEAKEST_MODE = 1e-6
#: the scaled final-state error that the modes left free together may cause at most
#: (:func:`negligible_modes`): 1e-2 of the verification's default ``verify.linear_rtol``
NEGLIGIBLE_SHARE = 1e-8
#: samples (at least; twice the states, or two per radian of the fastest mode, where
#: more) of the input's response over the time scale that set each row's scale and
#: measure the conditioning
RESPONSE_SAMPLES = 64


def _clusters(lam):
    """Index groups of eigenvalues within ``CLUSTER_RTOL`` (single linkage)."""
    n = lam.size
    tol = CLUSTER_RTOL * max(1.0, float(np.max(np.abs(lam))))
    parent = list(range(n))

    def root(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    close = np.abs(lam[:, None] - lam[None, :]) <= tol
    for i, j in zip(*np.nonzero(np.triu(close, 1)), strict=True):
        parent[root(i)] = root(j)
    groups = {}
    for i in range(n):
        groups.setdefault(root(i), []).append(i)
    return list(groups.values())


def _mirror(lam, group):
    """The indices of the conjugates of the eigenvalues ``group``."""
    return sorted(int(np.argmin(np.abs(lam - np.conj(lam[i])))) for i in group)


def _self_conjugate(lam, group):
    """The cluster holds the conjugate of each of its eigenvalues (a real cluster)."""
    return _mirror(lam, group) == sorted(group)


def _left_basis(A, lam, left, group):
    """Rows spanning the left invariant subspace of the eigenvalues ``group`` (complex)."""
    if len(group) == 1:
        return left[:, group].T
    mu = lam[group].mean()
    if _self_conjugate(lam, group):
        mu = mu.real  # a real cluster (the rigid body's double zero): a real basis
    n = A.shape[0]
    M = np.linalg.matrix_power(A.T - mu * np.eye(n), len(group))
    _, _, vh = np.linalg.svd(M)
    return vh[-len(group):].conj()


def modal_rows(A, B, horizon):
    """The mix ``R`` of the final conditions in the modes of ``A`` (see the module notes).

    Parameters
    ----------
    A : ndarray, shape (n, n)
        Continuous state matrix in the LP's scaled states.
    B : ndarray, shape (n,)
        Its input column (scaled).
    horizon : float
        The manoeuvre's time scale (s): each row is scaled by its largest
        response to an input sample within it; the gain in conditioning is
        measured over ``HORIZON`` time scales.

    Returns
    -------
    ndarray, shape (n, n), or None
        ``R`` (rows: modes); None where the modes do not give a well-conditioned
        basis, or condition the response less than ``MIN_GAIN`` times better than
        the states (then the conditions stay one per state).

    Examples
    --------
    A unit mass (one cluster, the double zero) is conditioned well enough in its
    states; two masses on a stiff spring are not:

    >>> import numpy as np
    >>> modal_rows(np.array([[0.0, 1.0], [0.0, 0.0]]), np.array([0.0, 1.0]), 1.0) is None
    True
    >>> import ctrlfric as cf
    >>> sys = cf.mass_spring_chain([1.0] * 6, 1e4)
    >>> modal_rows(sys.A, sys.B[:, 0], 1.0).shape
    (12, 12)
    """
    A = np.asarray(A, float) * (HORIZON * horizon)
    B = np.asarray(B, float).ravel() * (HORIZON * horizon)
    n = A.shape[0]
    if n < 2 or not np.all(np.isfinite(A)):
        return None
    try:
        lam, left = sl.eig(A, left=True, right=False)
    except (np.linalg.LinAlgError, ValueError):
        return None
    rows, done = [], set()
    for group in _clusters(lam):
        key = tuple(sorted(group))
        if key in done:
            continue
        basis = _left_basis(A, lam, left, group)
        if _self_conjugate(lam, group):
            # a real cluster: a real basis (a single real eigenvalue's vector is real up
            # to a complex factor, which the larger part removes)
            part = np.real(basis) if np.abs(np.real(basis)).sum() >= \
                np.abs(np.imag(basis)).sum() else np.imag(basis)
            rows.append(part)
        else:  # one of a conjugate pair of clusters: real and imaginary parts
            rows += [np.real(basis), np.imag(basis)]
            done.add(tuple(_mirror(lam, group)))
        done.add(key)
    W = np.vstack(rows)
    if W.shape != (n, n):
        return None
    W /= np.linalg.norm(W, axis=1, keepdims=True)
    # each row scaled by its largest response to an input sample over the time scale;
    # the conditioning measured over HORIZON time scales
    fastest = float(np.abs(lam).max())  # rad per horizon
    samples = int(max(RESPONSE_SAMPLES, 2 * n, np.ceil(2.0 * fastest)))
    if samples > MAX_RESPONSE_SAMPLES:  # the time scale spans too many fast periods
        return None
    aug = np.zeros((n + 1, n + 1))
    aug[:n, :n], aug[:n, n] = A, B
    step = sl.expm(aug / samples)
    Ad, Bd = step[:n, :n], step[:n, n]
    plain = impulse_responses(Ad, Bd, samples).T  # the scaled states' responses
    first = plain[:, :max(1, int(samples / HORIZON))]  # over the time scale itself
    peak = np.abs(W @ first).max(axis=1)
    reach = peak.max()
    if not np.isfinite(reach) or reach <= 0.0:
        return None
    W /= np.maximum(peak, WEAKEST_MODE * reach)[:, None]
    if not np.isfinite(W).all() or np.linalg.cond(W) > MAX_MIX_CONDITION:
        return None
    # used where it conditions the response better (the paper's plants keep theirs: a
    # sample interval spanning a fast mode's periods millions of times gives no modes)
    if MIN_GAIN * np.linalg.cond(W @ plain) > np.linalg.cond(plain):
        return None
    # every row peaks where the largest scaled state does: the rows, the knots and the
    # slack keep the magnitudes of the conditions one per state
    return W * np.abs(first).max()


def negligible_modes(mix, G, h, start, delta, reach_of_input, share=NEGLIGIBLE_SHARE):
    """The mixed final conditions no admissible input can move enough to matter.

    A chain of tens of masses pushed at one end has modes that the input
    hardly moves (its node sits near the pushed mass): on random 50-mass chains
    the largest change of the ten weakest that any input within the bounds
    makes over ``t_f`` leaves a scaled final-state error of 1e-14 to 1e-9.  Their
    rows are nearly zero and make every basis that holds them ill-conditioned
    (the response's condition number 2e11, 1.8e5 without them, at 1.3 times the
    rigid-body time).  Such a row may be left free: whatever the input does,
    the final state misses the target by at most the mode's reach times its
    column of the inverse mix.

    Parameters
    ----------
    mix : ndarray, shape (n, n)
        The rows ``W`` of the conditions (:func:`modal_rows`): ``q = W z``.
    G, h : ndarray
        The scaled final states as ``G w + h`` (``G`` of shape ``(n, N)``).
    start, delta : ndarray, shape (n,)
        ``W z_0`` and ``W (z_f - z_0)``: the rows ask ``q_N = start + alpha delta``
        with ``0 <= alpha <= 1``.
    reach_of_input : ndarray, shape (N,)
        The largest ``|w_k|`` the input bounds allow.
    share : float
        The scaled final-state error the free rows may cause together.

    Returns
    -------
    ndarray of bool, shape (n,)
        The rows to leave free (those of least reach first, while their errors
        sum to at most ``share``).

    Examples
    --------
    >>> import numpy as np
    >>> W = np.eye(2)
    >>> G = np.array([[1.0, 1.0], [1e-12, -1e-12]])
    >>> negligible_modes(W, G, np.zeros(2), np.zeros(2), np.zeros(2), np.ones(2)).tolist()
    [False, True]
    """
    Gm, hm = mix @ G, mix @ h
    reach = np.abs(Gm) @ reach_of_input + np.abs(hm - start) + np.abs(delta)
    impact = reach * np.abs(np.linalg.inv(mix)).max(axis=0)
    order = np.argsort(impact)
    free = np.zeros(mix.shape[0], bool)
    free[order[np.cumsum(impact[order]) <= share]] = True
    return free
