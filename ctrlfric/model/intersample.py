"""The plant's output between samples: the grid that resolves its fastest mode.

Inside interval ``k`` of a zero-order-hold input an output ``y = r . x`` at
``t_k + tau`` is ``c(tau) . x_k + g(tau) (u_k - bias)`` with
``c(tau) = r e^{A tau}`` and ``g(tau) = r int_0^tau e^{A s} B ds`` (exact).
:class:`IntersampleGrid` evaluates it on a sub-sample grid fine enough for
the plant's fastest mode (:func:`points_per_interval`) and refines its
extremes between grid points.  The engine's cut rows
(``ctrlfric._lp.cuts``) and the independent verification
(:mod:`ctrlfric.simulation.verify`) both stand on it; neither imports the
other.
"""

import numpy as np
from scipy.linalg import expm, matrix_balance

__all__ = ["IntersampleGrid", "fastest_period", "spans_half_period", "points_per_interval",
           "expm_batch", "BOUND_GRID_REFINEMENT"]

#: sub-sample points per period of the fastest mode
POINTS_PER_PERIOD = 16
#: fewest and most sub-sample points per interval
MIN_POINTS, MAX_POINTS = 16, 256
#: state bounds are checked between samples on this many times the velocity's points
#: (the cuts and the verification alike)
BOUND_GRID_REFINEMENT = 4


#: Taylor terms of the batched exponential (after scaling to a norm of at most 1/2:
#: the remainder is below 0.5^18 / 18!, far below rounding)
TAYLOR_TERMS = 18


def expm_batch(M, taus):
    """``expm(M tau)`` for every ``tau``, shape ``(len(taus), n, n)``.

    Scaling and squaring with a Taylor series, batched over ``taus`` (one
    :func:`scipy.linalg.expm` per value would cost a few hundred times more
    on the few-hundred points a cut check refines).

    Examples
    --------
    >>> import numpy as np
    >>> E = expm_batch(np.array([[0.0, 1.0], [-1.0, 0.0]]), [np.pi / 2])
    >>> np.round(E[0], 12) + 0.0
    array([[ 0.,  1.],
           [-1.,  0.]])
    """
    M = np.asarray(M, float)
    taus = np.asarray(taus, float)
    norm = np.abs(M).sum(axis=1).max() * np.abs(taus)
    squarings = np.maximum(0, np.ceil(np.log2(np.maximum(norm, 1e-300) / 0.5))).astype(int)
    X = M[None] * (taus / 2.0 ** squarings)[:, None, None]
    E = np.broadcast_to(np.eye(M.shape[0]), X.shape).copy()
    term = E.copy()
    for i in range(1, TAYLOR_TERMS + 1):
        term = term @ X / i
        E += term
    for s in range(int(squarings.max(initial=0))):
        more = squarings > s
        E[more] = E[more] @ E[more]
    return E


def fastest_period(A):
    """Shortest natural period of ``A`` (inf when it has no oscillatory or fast mode).

    Examples
    --------
    >>> import numpy as np
    >>> round(fastest_period(np.array([[0.0, 1.0], [-4.0, 0.0]])), 6)  # w = 2 rad/s
    3.141593
    """
    eig = np.abs(np.linalg.eigvals(np.asarray(A, float)))
    wmax = float(eig.max()) if eig.size else 0.0
    return 2 * np.pi / wmax if wmax > 0 else np.inf


def spans_half_period(dt, period):
    """The sample interval ``dt`` exceeds half of ``period`` (the fastest mode's): the
    grid cannot shape that mode (False for an infinite period).

    Examples
    --------
    >>> spans_half_period(0.6, 1.0), spans_half_period(0.5, 1.0), spans_half_period(9.0, np.inf)
    (True, False, False)
    """
    return bool(np.isfinite(period) and dt > 0.5 * period)


def points_per_interval(dt, period):
    """Sub-sample points that resolve ``period`` on an interval ``dt`` (at most ``MAX_POINTS``).

    Examples
    --------
    >>> points_per_interval(0.01, 1.0), points_per_interval(0.01, 0.001)
    (16, 160)
    """
    want = MIN_POINTS if not np.isfinite(period) else int(np.ceil(POINTS_PER_PERIOD * dt / period))
    return int(min(max(want, MIN_POINTS), MAX_POINTS))


class IntersampleGrid:
    """Rows ``c(tau)``, ``g(tau)`` of an output at the fractions ``j / M`` of an interval.

    The output ``y = r . x`` (the frictional velocity by default) at
    ``t_k + tau`` is ``c(tau) . x_k + g(tau) u_k`` for the held input ``u_k``,
    with ``c(tau) = r e^{A tau}`` and ``g(tau) = r int_0^tau e^{A s} B ds``.

    Parameters
    ----------
    A, B : ndarray
        Continuous-time plant (``B`` of shape ``(n,)``).
    velocity_index : int, optional
        Row of the frictional velocity (``r`` its unit vector).
    row : array_like, optional
        ``r`` for any other output (a :class:`~ctrlfric.StateBound`).

    Examples
    --------
    >>> import numpy as np
    >>> grid = IntersampleGrid(np.array([[0.0, 1.0], [0.0, 0.0]]), np.array([0.0, 1.0]), 1)
    >>> c, g = grid.rows(1.0, 4)  # a unit mass: v(tau) = v_k + tau u_k
    >>> c[:, 1], g
    (array([1., 1., 1.]), array([0.25, 0.5 , 0.75]))
    """

    def __init__(self, A, B, velocity_index=None, row=None):
        self.A, self.B = np.asarray(A, float), np.asarray(B, float)
        n = self.B.size
        if row is None:
            row = np.zeros(n)
            row[int(velocity_index)] = 1.0
        self.row = np.asarray(row, float)
        self.period = fastest_period(self.A)
        self._aug = np.zeros((n + 1, n + 1))  # [[A, B], [0, 0]]: exp gives (Phi, Gamma)
        self._aug[:n, :n] = self.A
        self._aug[:n, n] = self.B
        # balanced (a diagonal similarity of powers of two, exact): r e^{M tau} is
        # (r s) e^{Mb tau} / s, and |Mb| is near the fastest rate, not the stiffest entry
        _, (self._balance, _) = matrix_balance(self._aug, permute=False, separate=True)
        self._balanced = self._aug * self._balance[None, :] / self._balance[:, None]
        self._rate = float(np.abs(self._balanced).sum(axis=1).max())
        self._start = np.append(self.row, 0.0) * self._balance
        self._tables = {}

    def rows(self, dt, points):
        """``(c, g)`` of shape ``(points - 1, n)`` and ``(points - 1,)``: interior fractions."""
        n = self.B.size
        W = self._row_table(dt, points)[1:points]
        return W[:, :n], W[:, n]

    def _row_table(self, dt, steps):
        """``[c, g]`` at the fractions ``q / steps``, ``q = 0..steps`` (shape
        ``(steps + 1, n + 1)``): the row ``r`` carried through ``e^{M dt / steps}`` one
        step at a time (a vector times a matrix a step, not a matrix product)."""
        key = (float(dt), int(steps))
        hit = self._tables.get(key)
        if hit is None:
            step = expm(self._balanced * (dt / steps))
            W = np.empty((steps + 1, self._start.size))
            W[0] = self._start
            for q in range(steps):
                W[q + 1] = W[q] @ step
            hit = W / self._balance
            hit.setflags(write=False)
            if len(self._tables) > 64:
                self._tables.clear()
            self._tables[key] = hit
        return hit

    def row_at(self, dt, fraction):
        """``(c, g)`` at ``tau = fraction dt``."""
        c, g = self.rows_at(dt, [fraction])
        return c[0], g[0]

    def rows_at(self, dt, fractions):
        """``(c, g)`` at ``tau = f dt`` for every ``f`` in ``fractions``: shapes
        ``(m, n)`` and ``(m,)``.

        Exact to rounding: ``tau`` splits into ``q dt / K`` and a remainder of at most
        ``dt / K``, with ``K`` from the balanced ``[[A, B], [0, 0]]`` so that the
        remainder's exponent has a norm of at most 1/2; the row at ``q dt / K`` comes
        from a table (``_row_table``) and the remainder's exponential is a Taylor
        series applied to that row (vectors times the matrix, no matrix
        exponential per point).  Fractions outside ``[0, 1]`` take
        :func:`expm_batch`.
        """
        n = self.B.size
        f = np.asarray(fractions, float).ravel()
        if f.size and (f.min() < 0.0 or f.max() > 1.0):
            E = expm_batch(self._aug, dt * f)
            return E[:, :n, :n].transpose(0, 2, 1) @ self.row, E[:, :n, n] @ self.row
        steps = max(1, int(np.ceil(self._rate * abs(dt) / 0.5)))
        table = self._row_table(dt, steps) * self._balance
        q = np.minimum(np.floor(f * steps).astype(int), steps)
        rest = (dt * (f - q / steps))[:, None]
        term = table[q]
        W = term.copy()
        for i in range(1, TAYLOR_TERMS + 1):
            term = (term @ self._balanced) * (rest / i)
            W += term
        W /= self._balance
        return W[:, :n], W[:, n]

    def minima(self, states, inputs, bias, dt, points, sign=1.0, below=np.inf, values=None,
               edges=False):
        """Smallest output of every interval and where it is (fraction of ``dt``).

        The grid minimum (samples included) is refined by the vertex of the
        parabola through it and its neighbours, evaluated exactly where it
        lies lower (and below ``below``: only dips that could pass a bound
        need the exact value): a narrow dip between grid points is found too.
        With ``edges``, a minimum at a sample is refined as well where the
        output leaves it downwards (its exact slope there, from ``A`` and
        ``B``, and the next grid point give the parabola): an output whose
        curvature jumps with the input dips just after a sample that holds it
        on a bound.  With ``sign=-1`` the minima of ``-y``: the output's
        maxima, negated.  ``values``: the :meth:`grid_values` of these
        arguments, if at hand.
        """
        V = sign * (self.grid_values(states, inputs, bias, dt, points) if values is None
                    else values)
        N = V.shape[1]
        j = np.argmin(V, axis=0)
        lo, hi = np.clip(j - 1, 0, points), np.clip(j + 1, 0, points)
        cols = np.arange(N)
        va, vb, vc = V[lo, cols], V[j, cols], V[hi, cols]
        d2 = va - 2 * vb + vc
        inside = (lo < j) & (j < hi) & (d2 > 0)
        shift = np.where(inside, 0.5 * (va - vc) / np.where(inside, d2, 1.0), 0.0)
        frac = (j + shift) / points
        best = V[j, cols].copy()
        guess = vb - 0.125 * (vc - va) ** 2 / np.where(inside, d2, 1.0)
        if edges:
            u = np.asarray(inputs, float) - bias
            cA, cB = self.row @ self.A, self.row @ self.B
            h = 1.0 / points
            for at, x, near, out in ((j == 0, states[:, :-1], V[1], 1.0),
                                     (j == points, states[:, 1:], V[points - 1], -1.0)):
                # d/df of sign * y at the sample, into the interval (out = 1: forward)
                slope = out * sign * dt * (cA @ x + cB * u)
                curve = (near - vb - slope * h) / h ** 2
                ok = at & (slope < 0) & (curve > 0)
                step = np.where(ok, -slope / (2 * np.where(ok, curve, 1.0)), 0.0)
                frac = np.where(ok, np.clip(j / points + out * step, h * 1e-3, 1 - h * 1e-3),
                                frac)
                guess = np.where(ok, vb - slope ** 2 / (4 * np.where(ok, curve, 1.0)), guess)
                inside = inside | ok
        dips = np.flatnonzero(inside & (guess < best) & (guess < below))
        if dips.size:
            c, g = self.rows_at(dt, frac[dips])
            exact = sign * (np.einsum("kn,nk->k", c, states[:, dips])
                            + g * (np.asarray(inputs, float)[dips] - bias))
            best[dips] = np.minimum(best[dips], exact)
        return best, np.where(inside, frac, j / points)

    def grid_values(self, states, inputs, bias, dt, points):
        """Output at the fractions ``j / points``, ``j = 0..points`` (samples included) of
        every interval, shape ``(points + 1, N)``.

        Examples
        --------
        >>> import numpy as np
        >>> grid = IntersampleGrid(np.array([[0.0, 1.0], [0.0, 0.0]]), np.array([0.0, 1.0]), 1)
        >>> grid.grid_values(np.array([[0.0, 0.5], [0.0, 1.0]]), [1.0], 0.0, 1.0, 4)[:, 0]
        array([0.  , 0.25, 0.5 , 0.75, 1.  ])
        """
        v = self.row @ states
        return np.vstack([v[:-1], self.velocities(states, inputs, bias, dt, points), v[1:]])

    def velocities(self, states, inputs, bias, dt, points):
        """Output at the interior points of every interval, shape ``(points - 1, N)``."""
        c, g = self.rows(dt, points)
        return c @ states[:, :-1] + g[:, None] * (np.asarray(inputs) - bias)[None, :]
