"""Spring-mass-damper chains (paper Figure 1, Eq. 1) as python-control plants."""

import re

import control as ct
import numpy as np

from ..exceptions import ModelError
from ..validation import finite_array

__all__ = ["MassSpringChain", "mass_spring_chain"]


def _per_link(value, nlinks, name, *, positive):
    """Broadcast a scalar or check a per-link sequence."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as err:
        raise ModelError(f"{name} must be numeric, got {value!r}") from err
    if arr.ndim == 0:
        arr = np.full(nlinks, float(arr))
    arr = arr.ravel()
    if arr.size != nlinks:
        raise ModelError(f"{name} must be a scalar or have {nlinks} entries "
                         f"(one per link between {nlinks + 1} masses), got {arr.size}")
    if not np.all(np.isfinite(arr)):
        raise ModelError(f"{name} contains NaN or inf: {arr}")
    if positive and np.any(arr <= 0):
        raise ModelError(f"every entry of {name} must be positive, got {arr}")
    if not positive and np.any(arr < 0):
        raise ModelError(f"every entry of {name} must be nonnegative, got {arr}")
    return arr


class MassSpringChain:
    """A chain of masses joined by springs and dampers, the plant of the paper's equation (1).

    Mass ``i`` is joined to mass ``i + 1`` by spring ``k_{i+1}`` and damper
    ``c_{i+1}``; the chain floats (no spring to ground).  The single input
    force ``u`` and the friction act on mass ``actuated`` (zero-based), as in
    the paper's Figure 1.

    Parameters
    ----------
    masses : array_like
        Masses ``m_1 .. m_n`` in kg, all positive, ``n >= 1``.
    springs : float or array_like
        Spring constants in N/m, one per link (``n - 1``) or one scalar for
        every link; all positive.
    dampers : float or array_like, optional
        Damping coefficients in N s/m, one per link or a scalar; default 0.
    actuated : int, optional
        Zero-based index of the mass that the input (and friction) act on
        (the states are labelled from 1, as in the paper: ``actuated=0`` pushes
        the mass whose states are ``x1`` and ``v1``; the CLI's ``--actuated``
        uses the same zero-based index).

    Attributes
    ----------
    M, C, K : ndarray
        Mass, damping and stiffness matrices of Eq. (1).
    nmasses : int
        Number of masses ``n``.

    Examples
    --------
    >>> import ctrlfric as cf
    >>> chain = cf.MassSpringChain([80, 100], 111111.1111)
    >>> chain.K
    array([[ 111111.1111, -111111.1111],
           [-111111.1111,  111111.1111]])
    >>> chain.parameters()['m2']
    100.0
    """

    def __init__(self, masses, springs, dampers=0.0, actuated=0):
        masses = np.asarray(finite_array(masses, "masses", error=ModelError), dtype=float)
        if masses.ndim > 1:
            raise ModelError(f"masses must be a flat list of masses in kg, got an array of "
                             f"shape {masses.shape}")
        masses = masses.ravel()
        if masses.size < 1:
            raise ModelError("masses must contain at least one mass")
        if np.any(masses <= 0):
            raise ModelError(f"every mass must be positive, got {masses}")
        nlinks = masses.size - 1
        self.masses = masses
        self.springs = _per_link(springs, nlinks, "springs", positive=True)
        self.dampers = _per_link(dampers, nlinks, "dampers", positive=False)
        if isinstance(actuated, bool) or not isinstance(actuated, int | np.integer) \
                or not 0 <= actuated < masses.size:
            raise ModelError(f"actuated must be a mass index from 0 to {masses.size - 1}, "
                             f"got {actuated!r}")
        self.actuated = int(actuated)

    @property
    def nmasses(self):
        """Number of masses in the chain."""
        return self.masses.size

    @staticmethod
    def _link_matrix(values, n):
        mat = np.zeros((n, n))
        for i, v in enumerate(values):
            mat[i:i + 2, i:i + 2] += v * np.array([[1.0, -1.0], [-1.0, 1.0]])
        return mat

    @property
    def M(self):
        """Diagonal mass matrix."""
        return np.diag(self.masses)

    @property
    def K(self):
        """Stiffness matrix of the floating chain."""
        return self._link_matrix(self.springs, self.nmasses)

    @property
    def C(self):
        """Damping matrix of the floating chain."""
        return self._link_matrix(self.dampers, self.nmasses)

    @property
    def D(self):
        """Control influence vector of Eq. (1): one on the actuated mass."""
        d = np.zeros(self.nmasses)
        d[self.actuated] = 1.0
        return d

    def matrices(self):
        """Return the first-order matrices ``(A, B)`` for ``x = [q; qdot]``."""
        n = self.nmasses
        minv = 1.0 / self.masses
        A = np.zeros((2 * n, 2 * n))
        A[:n, n:] = np.eye(n)
        A[n:, :n] = -minv[:, None] * self.K
        A[n:, n:] = -minv[:, None] * self.C
        B = np.zeros((2 * n, 1))
        B[n:, 0] = minv * self.D
        return A, B

    def state_names(self):
        """Names ``x1..xn, v1..vn`` of the states."""
        n = self.nmasses
        return [f"x{i + 1}" for i in range(n)] + [f"v{i + 1}" for i in range(n)]

    def statespace(self, name=None):
        """Return the chain as a :class:`control.StateSpace`.

        The states are ``x1..xn, v1..vn``, the input ``u`` and the outputs the
        positions ``x1..xn``.
        """
        A, B = self.matrices()
        n = self.nmasses
        Cout = np.hstack([np.eye(n), np.zeros((n, n))])
        return ct.ss(A, B, Cout, np.zeros((n, 1)), states=self.state_names(),
                     inputs=["u"], outputs=[f"x{i + 1}" for i in range(n)], name=name)

    # ---- parameters -------------------------------------------------------
    def parameters(self):
        """Return the named parameters ``m1.., k1.., c1..`` as a dict."""
        out = {f"m{i + 1}": float(m) for i, m in enumerate(self.masses)}
        out.update({f"k{i + 1}": float(k) for i, k in enumerate(self.springs)})
        out.update({f"c{i + 1}": float(c) for i, c in enumerate(self.dampers)})
        return out

    def parameter_names(self):
        """Names accepted by :meth:`scaled`: ``m1.., k1.., c1..`` and ``k``, ``c``, ``m``."""
        return list(self.parameters()) + ["k", "c", "m"]

    def scaled(self, name, factor):
        """Return a copy with parameter ``name`` multiplied by ``factor``.

        ``name`` is one of :meth:`parameter_names`; ``k``, ``c`` and ``m``
        scale every spring, damper or mass together (the paper's Eq. 25 varies
        both springs together).

        Examples
        --------
        >>> import ctrlfric as cf
        >>> cf.MassSpringChain([1, 1], 1.0).scaled('k', 1.2).springs
        array([1.2])
        """
        masses, springs, dampers = self.masses.copy(), self.springs.copy(), self.dampers.copy()
        arrays = {"m": masses, "k": springs, "c": dampers}
        match = re.fullmatch(r"([mkc])(\d*)", str(name))
        if not match:
            raise ModelError(f"unknown parameter {name!r}; use one of {self.parameter_names()}")
        kind, index = match.groups()
        arr = arrays[kind]
        if index:
            i = int(index) - 1
            if not 0 <= i < arr.size:
                raise ModelError(f"unknown parameter {name!r}; use one of "
                                 f"{self.parameter_names()}")
            arr[i] *= factor
        else:
            arr *= factor
        return MassSpringChain(masses, springs, dampers, self.actuated)

    def __repr__(self):
        return (f"MassSpringChain(masses={self.masses.tolist()}, "
                f"springs={self.springs.tolist()}, dampers={self.dampers.tolist()}, "
                f"actuated={self.actuated})")


def mass_spring_chain(masses, springs, dampers=0.0, actuated=0, name=None):
    """Create the state-space model of a spring-mass-damper chain.

    Parameters
    ----------
    masses : array_like
        Masses ``m_1 .. m_n`` in kg.
    springs : float or array_like
        Spring constants, one per link or one scalar for all links.
    dampers : float or array_like, optional
        Damping coefficients, one per link or a scalar; default 0.
    actuated : int, optional
        Zero-based index of the mass pushed by the input (and subject to
        friction); default 0, the paper's choice.  States are labelled from 1
        (``actuated=1`` pushes the mass with states ``x2``, ``v2``); the CLI's
        ``--actuated`` takes the same zero-based index.
    name : str, optional
        System name passed to :func:`control.ss`.

    Returns
    -------
    control.StateSpace
        States ``x1..xn, v1..vn``, input ``u``, outputs ``x1..xn``
        (Eq. 1 written as ``xdot = A x + B u``).

    Raises
    ------
    ModelError
        Nonpositive masses or springs, negative dampers, NaN/inf, or a bad
        ``actuated`` index.

    Examples
    --------
    >>> import ctrlfric as cf
    >>> sys = cf.mass_spring_chain([1, 1], 1.0)
    >>> sys.state_labels
    ['x1', 'x2', 'v1', 'v2']
    >>> sys.B.ravel()
    array([0., 0., 1., 0.])
    """
    return MassSpringChain(masses, springs, dampers, actuated).statespace(name=name)
