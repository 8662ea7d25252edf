"""Zero-order-hold flows of a plant in any state basis, accurate where ``expm`` is not.

``scipy.linalg.expm`` is accurate relative to ``|M tau|``.  In a state basis that
mixes states of very different sizes, ``|A|`` is many times the spectral radius
even after a diagonal balance, and ``exp(A dt)`` loses digits: a 1 : 1.23 kg chain
on a 4.3e5 N/m spring in a random basis (condition number 30) has ``|A|`` = 1.5e7
for modes of 887 rad/s, and ``exp(A dt)`` over one 17 ms interval is wrong by 1e-5
of its size, which left a design 3e-6 ``L`` off its target in the chain's own
coordinates while its LP, built on the same exponentials, claimed 1e-9.

:func:`zoh_flows` computes the flows of such a matrix in its **modal basis**
``S``: the real and imaginary parts of the eigenvectors of the modes that move
(each 2 x 2 block ``[[s, w], [-w, s]]`` is normal) and an orthonormal Schur basis
of the slow cluster (the rigid-body modes, a Jordan block whose eigenvectors are
parallel).  There ``|S^-1 A S|`` is of the order of the spectral radius, and the
flows ``S exp(S^-1 A S tau) S^-1`` are accurate to ``eps cond(S)``.  A matrix that
balancing already makes well-conditioned (every chain in its own basis) keeps
``expm`` as it is, and so does one whose modal basis is ill-conditioned (repeated
defective modes), where nothing better is at hand.
"""

import numpy as np
from scipy.linalg import expm, matrix_balance, schur

__all__ = ["zoh_flows", "modal_basis", "SLOW_MODE_RTOL"]

#: modes slower than this fraction of |A| are rigid-body modes (no period)
SLOW_MODE_RTOL = 1e-6
#: ``|A|`` (balanced) above this many spectral radii is computed in the modal basis
NONNORMAL_RATIO = 100.0
#: a modal basis of a larger condition number is not used
MAX_BASIS_CONDITION = 1e10
#: modal bases (with their inverse and the matrix in them) kept, by the matrix's bytes
_CACHE_SIZE = 64
_bases = {}


def _modal_transform(A):
    """``(S, S^-1, S^-1 A S)`` of the modal basis, or None (see :func:`modal_basis`)."""
    n = A.shape[0]
    norm = np.linalg.norm(A, 2)
    if n == 0 or norm == 0:
        return None
    _, (scale, _) = matrix_balance(A, permute=False, separate=True)
    balanced = np.linalg.norm(A * scale[None, :] / scale[:, None], 2)
    w, V = np.linalg.eig(A)
    radius = float(np.abs(w).max())
    if balanced <= NONNORMAL_RATIO * max(radius, 1e-300):
        return None
    slow = SLOW_MODE_RTOL * norm
    _, Z, k = schur(A, output="real", sort=lambda re, im: np.hypot(re, im) <= slow)
    cols = [Z[:, :k]]
    for i in np.flatnonzero(np.abs(w) > slow):
        if w[i].imag > 0:
            cols.append(_mode_plane(V[:, i]))
        elif w[i].imag == 0:
            cols.append(V[:, i].real[:, None] / np.linalg.norm(V[:, i].real))
    S = np.hstack(cols)
    if S.shape != (n, n):
        return None
    if not np.linalg.cond(S) <= MAX_BASIS_CONDITION:
        return None
    return S, np.linalg.inv(S), np.linalg.solve(S, A @ S)


def _mode_plane(v):
    """``[a, b]`` spanning the real plane of the complex eigenvector ``v``: ``v`` turned so
    that ``a`` and ``b`` are orthogonal, both scaled by one factor (so that the mode's block
    stays the normal ``[[s, w], [-w, s]]``; scaling each alone would skew it by the
    square of their ratio, which is the mode's frequency in a position-velocity basis)."""
    a, b = v.real, v.imag
    theta = 0.5 * np.arctan2(-2.0 * (a @ b), a @ a - b @ b)
    a, b = a * np.cos(theta) - b * np.sin(theta), a * np.sin(theta) + b * np.cos(theta)
    return np.column_stack([a, b]) / max(np.linalg.norm(a), np.linalg.norm(b))


def modal_basis(A):
    """The modal basis ``S`` of the module notes, or None where ``expm`` of ``A`` itself
    is the better computation (cached per matrix).

    Examples
    --------
    >>> import numpy as np
    >>> modal_basis(np.array([[0.0, 1.0], [-4.0, 0.0]])) is None  # balanced: expm is fine
    True
    """
    transform = _transform(A)
    return None if transform is None else transform[0]


def _transform(A):
    """:func:`_modal_transform` of ``A``, cached by its bytes."""
    A = np.asarray(A, float)
    key = (A.shape, A.tobytes())
    if key not in _bases:
        if len(_bases) >= _CACHE_SIZE:
            _bases.clear()
        _bases[key] = _modal_transform(A)
    return _bases[key]


def zoh_flows(A, B, taus):
    """``[(Phi(tau), Gamma(tau))]`` of the ZOH model ``dx/dt = A x + B u`` at each ``tau``,
    in the modal basis where the state basis makes ``expm`` inaccurate (module notes).

    Parameters
    ----------
    A : array_like, shape (n, n)
    B : array_like, shape (n, m)
    taus : sequence of float

    Examples
    --------
    >>> import numpy as np
    >>> Phi, Gam = zoh_flows([[0.0, 1.0], [0.0, 0.0]], [[0.0], [1.0]], [2.0])[0]
    >>> Phi.tolist(), Gam.ravel().tolist()
    ([[1.0, 2.0], [0.0, 1.0]], [2.0, 2.0])
    """
    A = np.asarray(A, float)
    n = A.shape[0]
    B = np.asarray(B, float).reshape(n, -1)
    m = B.shape[1]
    transform = _transform(A)
    if transform is not None:
        S, S_inv, A_modal = transform
        B_modal = np.linalg.solve(S, B)
    else:
        S, A_modal, B_modal = None, A, B
    aug = np.zeros((n + m, n + m))
    aug[:n, :n] = A_modal
    aug[:n, n:] = B_modal
    out = []
    for tau in taus:
        E = expm(aug * tau)
        if S is None:
            out.append((E[:n, :n], E[:n, n:]))
        else:
            out.append((S @ E[:n, :n] @ S_inv, S @ E[:n, n:]))
    return out
