"""The sampled LP in the paper's condensed form, solved by a warm-started dual simplex.

The paper eliminates the states (Eqs. 7 and 12): with ``z_k = sum_{j<k}
A_d^(k-1-j) B_d w_j + q_k`` every condition on the states is a row over the
``N`` inputs alone.  The final conditions are then a handful of dense rows,
and the conditions at every sample (the velocity floor of Eq. 10, the
user's state bounds) are *generated*: the LP starts with the rows that were
active at the last final time on the same grid, the inputs are propagated,
and the rows they violate are added, until none is.  A relaxation's optimum
that meets every row is the optimum of the whole LP, and a relaxation's
reach value bounds the whole LP's from above, so a final time it rejects is
rejected by the whole LP too.

Where the frictional body slides the rows in play are few, and HiGHS's
dual simplex (:mod:`highspy`) solves the LP in a few dozen pivots, warm
from the basis of the previous LP on the same grid: a few milliseconds at
``N = 400`` against the banded interior-point LP's ten.  Where the body
sticks for many samples the velocity rows of the stuck phase are all
active, dense, and the banded form of :mod:`ctrlfric.lp` (states as
variables, the velocity floor as bounds, Clarabel) is faster:
:meth:`CondensedLP.solve` gives up (returns None) once more than
``max_rows`` sample rows are in play, and that grid stays banded.

The solution is a vertex: its inputs, propagated through the LP's discrete
model, meet the rows to the simplex's feasibility tolerance (1e-10 on the
scaled rows, the smallest HiGHS accepts), so the final-state error of a
design is about 1e-12 of the move length.

The derivative ``dphi/dt_f`` of the reach value comes from the row duals
(envelope theorem): with the solution fixed, every row's activity is
evaluated again at ``t_f (1 + 1e-7)``.
"""

import numpy as np
import scipy.sparse as sp

from .lpsolvers import HIGHS_MIN_TOL
from .responses import implied_rows, impulse_responses

__all__ = ["CondensedLP"]

#: sample rows in play above which a grid is handed to the banded interior-point LP.  A
#: dense row costs the simplex about N, the banded LP costs about N in all: the two
#: break even at a number of rows that does not depend on N (measured: 150-250 on the
#: paper's plant at N = 400 and 1600)
MAX_ROWS = 200
#: rounds of row generation in one solve before the grid is handed over
MAX_GENERATION_ROUNDS = 12
#: relative step in t_f of the derivative's second evaluation (as RestToRestLP's)
DERIVATIVE_STEP = 1e-7


def _states(P, Q, w):
    """``z_k = sum_{j<k} P[k-1-j] w_j + Q[k]`` for ``k = 0..N`` (columns), by FFT."""
    from scipy.signal import fftconvolve

    N = w.size
    forced = fftconvolve(P, w[:, None], axes=0)[:N]  # row k-1 holds sum_{j<k} P[k-1-j] w_j
    z = Q.copy()
    z[1:] += forced
    return z.T


class _Rows:
    """Rows ``lower <= a . (w, alpha, sigma) + const <= upper`` of one condensed LP.

    ``const`` holds the part that moves with ``t_f`` (the free response),
    ``lower`` and ``upper`` do not: the duals then give ``dphi/dt_f`` from the
    rows at a second ``t_f``.
    """

    def __init__(self, ncol):
        self.ncol = ncol
        self.blocks, self.const, self.lower, self.upper = [], [], [], []

    def add(self, a, const, lower, upper):
        a = np.atleast_2d(a)
        m = a.shape[0]
        self.blocks.append(a)
        self.const.append(np.broadcast_to(np.asarray(const, float), (m,)))
        self.lower.append(np.broadcast_to(np.asarray(lower, float), (m,)))
        self.upper.append(np.broadcast_to(np.asarray(upper, float), (m,)))

    def finish(self):
        """``(A, const, lower, upper)`` with ``A`` dense, shape ``(m, ncol)``."""
        if not self.blocks:
            z = np.zeros(0)
            return np.zeros((0, self.ncol)), z, z, z
        return (np.vstack(self.blocks), np.concatenate(self.const),
                np.concatenate(self.lower), np.concatenate(self.upper))


class CondensedLP:
    """The condensed form of a :class:`~ctrlfric.lp.RestToRestLP`, with row generation.

    One object per LP: it keeps, per sample count ``N``, the sample rows in
    play and the last simplex basis, so that the LPs of a minimum-time search
    start warm.

    Parameters
    ----------
    lp : RestToRestLP
        The LP (model, scaling, bounds, cuts and state bounds).
    """

    def __init__(self, lp):
        self.lp = lp
        #: per N: the sample rows in play, as (kind, k) with kind -1 the velocity floor
        #: and b >= 0 state bound b
        self.working = {}
        #: per N: (row keys, column status, row status) of the last basis
        self._basis = {}
        #: grids handed to the banded LP (too many rows in play)
        self.banded = set()

    def _seed(self, N):
        """Rows in play on a new grid ``N``: the images of the next coarser grid's.

        A row at coarse sample ``k`` maps to the nearest fine sample, and a run
        of consecutive coarse rows to the whole fine run between them (a stuck
        or touching phase keeps its length in time).  A coarser grid handed to
        the banded LP hands this one over too (returns None).
        """
        coarser = [n for n in set(self.working) | self.banded if n < N]
        if not coarser:
            return set()
        Nc = max(coarser)
        if Nc in self.banded:
            return None
        rows, ratio = self.working[Nc], N / Nc
        seed = set()
        for kind, k in rows:
            first = int(round(k * ratio))
            last = int(round((k + 1) * ratio)) if (kind, k + 1) in rows else first
            seed.update((kind, j) for j in range(max(first, 1), min(last, N - 1) + 1))
        return seed

    # ------------------------------------------------------------------
    def _responses(self, tf, N):
        """``P[i] = A_s^i B_s`` (``i < N``) and ``Q[k]`` the free response (``k <= N``)."""
        lp = self.lp
        As, Bs, bias = lp._scaled_model(tf, N)
        z0 = lp.x0 / lp.state_scale
        P = impulse_responses(As, Bs, N)
        Q = impulse_responses(As, z0, N + 1)
        Q[1:] += np.cumsum(impulse_responses(As, bias, N), axis=0)
        return P, Q

    def _sample_row(self, kind, P, Q, N, k):
        """State coefficients, lower and upper bound of sample row ``(kind, k)``."""
        lp = self.lp
        if kind < 0:  # velocity floor v_k >= eps (scaled)
            s = np.zeros(lp.plant.nstates)
            vel = lp.plant.velocity_index
            s[vel] = 1.0
            return s, lp.velocity_floor / lp.state_scale[vel], np.inf
        cb, lo, hi = lp.state_bounds[kind]
        r = lp.bound_scale(kind)
        return cb * lp.state_scale / r, lo / r, hi / r

    def _sample_kinds(self):
        lp = self.lp
        return ([-1] if lp.frictional else []) + list(range(len(lp.state_bounds)))

    def rows(self, tf, N, keys, used=None):
        """The condensed rows at ``tf``: final conditions, cuts, slew rate, and the
        sample rows ``keys`` (in that order).

        Columns: the ``N`` scaled inputs, ``alpha``, ``sigma``.  ``used`` forces
        the final conditions kept (by default those :func:`~ctrlfric.lp.implied_rows`
        does not drop).

        Returns
        -------
        (A, const, lower, upper), row_keys, used, (P, Q)
        """
        lp = self.lp
        P, Q = self._responses(tf, N)
        ncol = N + 2
        rows = _Rows(ncol)
        D = lp.state_scale
        z0, zf = lp.x0 / D, lp.xf / D
        # final conditions |z_N - z0 - alpha (zf - z0)| <= sigma + box (Eqs. 5-7)
        fixed = lp.fixed_final
        used = self._final_rows(P, Q, N) if used is None else used
        G = P[::-1][:, fixed[used]].T
        delta = (zf - z0)[fixed[used]]
        box = lp.final_box[used]
        a = np.hstack([G, -delta[:, None], np.zeros((used.size, 1))])
        const = (Q[N] - z0)[fixed[used]]
        sig = np.zeros(ncol)
        sig[N + 1] = 1.0
        rows.add(a - sig, const, -np.inf, box)
        rows.add(a + sig, const, -box, np.inf)
        row_keys = [("final+", int(i)) for i in used] + [("final-", int(i)) for i in used]
        # cuts (elastic): state_coef . z_k + input_coef w_k + sigma >= bound
        k, state_coef, input_coef, bound, cut_keys = lp.cut_terms(tf, N, keys=True)
        if k.size:
            a = self._condense(state_coef, k, P, ncol)
            inside = np.flatnonzero(k < N)
            a[inside, k[inside]] += input_coef[inside]
            a[:, N + 1] = 1.0
            rows.add(a, np.einsum("ij,ij->i", state_coef, Q[k]), bound, np.inf)
            row_keys += [("cut",) + key for key in cut_keys]
        # slew rate |w_{j+1} - w_j| <= slew / max|u| (ranged rows, two entries each)
        if lp.slew_rate is not None:
            m = lp.slew_rate / lp.input_scale
            j = np.arange(N - 1)
            a = np.zeros((N - 1, ncol))
            a[j, j + 1], a[j, j] = 1.0 / m, -1.0 / m
            rows.add(a, 0.0, -1.0, 1.0)
            row_keys += [("slew", int(i)) for i in j]
        if keys:
            rows.add(*self.sample_rows(keys, P, Q, ncol))
            row_keys += [("sample",) + tuple(key) for key in keys]
        return rows.finish(), row_keys, used, (P, Q)

    def sample_rows(self, keys, P, Q, ncol):
        """Condensed rows ``(a, const, lower, upper)`` of the sample rows ``keys``."""
        coef, lower, upper = zip(*(self._sample_row(kind) for kind, _ in keys), strict=True)
        coef = np.asarray(coef)
        ks = np.array([k for _, k in keys])
        return (self._condense(coef, ks, P, ncol), np.einsum("ij,ij->i", coef, Q[ks]),
                np.asarray(lower), np.asarray(upper))

    def _sample_row(self, kind):
        """State coefficients, lower and upper bound (scaled) of a sample row's kind:
        -1 the velocity floor (Eq. 10), ``b >= 0`` state bound ``b``."""
        lp = self.lp
        if kind < 0:
            s = np.zeros(lp.plant.nstates)
            vel = lp.plant.velocity_index
            s[vel] = 1.0
            return s, lp.velocity_floor / lp.state_scale[vel], np.inf
        cb, lo, hi = lp.state_bounds[kind]
        r = lp.bound_scale(kind)
        return cb * lp.state_scale / r, lo / r, hi / r

    def _sample_kinds(self):
        return ([-1] if self.lp.frictional else []) + list(range(len(self.lp.state_bounds)))

    def _final_rows(self, P, Q, N):
        """Positions in ``fixed_final`` of the final conditions kept (as the banded LP)."""
        lp = self.lp
        fixed = lp.fixed_final
        candidates = ~np.isin(fixed, lp.tracked) & (lp.final_box == 0)
        if not candidates.any():
            return np.arange(fixed.size)
        D = lp.state_scale
        z0, zf = lp.x0 / D, lp.xf / D
        G = P[::-1][:, fixed].T
        offsets = np.column_stack([(Q[N] - z0)[fixed], (zf - z0)[fixed]])
        return np.flatnonzero(~implied_rows(G, offsets, candidates=candidates))

    @staticmethod
    def _condense(state_coef, k, P, ncol):
        """Rows ``state_coef[i] . z_{k_i}`` over the inputs: ``s . P[k-1-j]`` at ``j < k``."""
        N = P.shape[0]
        SP = state_coef @ P.T  # SP[i, t] = s_i . A^t B
        lag = k[:, None] - 1 - np.arange(N)[None, :]
        a = np.zeros((k.size, ncol))
        a[:, :N] = np.where(lag >= 0, np.take_along_axis(SP, np.clip(lag, 0, N - 1), 1), 0.0)
        return a

    def _columns(self, N, exact):
        """Cost and bounds of the columns: scaled inputs (Eqs. 11, 13, 16), alpha, sigma."""
        lp = self.lp
        lb = np.full(N + 2, lp.umin / lp.input_scale)
        ub = np.full(N + 2, lp.umax / lp.input_scale)
        if lp.breakaway is not None:
            lb[0] = max(lb[0], lp.breakaway / lp.input_scale)
        c = np.zeros(N + 2)
        lb[N + 1], ub[N + 1] = 0.0, np.inf
        if exact:  # alpha = 1: the smallest slack sigma is 0 where the target is reachable
            lb[N] = ub[N] = 1.0
            c[N + 1] = 1.0
        else:
            lb[N], ub[N] = -np.inf, np.inf
            c[N] = -1.0
            c[N + 1] = lp.elastic_penalty
        return c, lb, ub

    # ------------------------------------------------------------------
    def violated(self, z, N, tol):
        """Sample rows ``(kind, k)`` not in play that the scaled states ``z`` violate
        by more than ``tol``."""
        play = self.working.setdefault(N, set())
        found = []
        for kind in self._sample_kinds():
            s, lo, hi = self._sample_row(kind)
            values = s @ z[:, 1:N]
            bad = np.flatnonzero((values < lo - tol) | (values > hi + tol)) + 1
            found += [(kind, int(k)) for k in bad if (kind, int(k)) not in play]
        return found

    def solve(self, tf, N, exact=False, derivative=False, time_limit=None):
        """Solve the condensed LP at ``tf`` with row generation.

        Returns
        -------
        (status, x, z, iterations, dphi_dtf) or None
            ``status`` 'optimal' or 'infeasible'; ``x`` the columns (scaled
            inputs, ``alpha``, ``sigma``), ``z`` the scaled states at the
            samples (propagated), ``dphi_dtf`` when asked for (reach form).
            None when this grid is better solved banded (too many sample rows
            in play, or the simplex failed): the caller solves it so.
        """
        import highspy

        if N in self.banded:
            return None
        if N not in self.working:
            seed = self._seed(N)
            if seed is None or len(seed) > MAX_ROWS:
                self.banded.add(N)
                return None
            self.working[N] = seed
        lp = self.lp
        tol = max(lp.exact_tol if exact else lp.tol, HIGHS_MIN_TOL)
        play = self.working[N]
        keys = sorted(play)
        (A, const, lower, upper), row_keys, used, (P, Q) = self.rows(tf, N, keys)
        c, lb, ub = self._columns(N, exact)
        h = _highs()
        h.setOptionValue("presolve", "off")
        h.setOptionValue("simplex_scale_strategy", 0)
        h.setOptionValue("primal_feasibility_tolerance", tol)
        h.setOptionValue("dual_feasibility_tolerance", tol)
        if time_limit is not None:
            h.setOptionValue("time_limit", float(time_limit))
        model = highspy.HighsLp()
        model.num_col_, model.num_row_ = N + 2, A.shape[0]
        model.col_cost_, model.col_lower_, model.col_upper_ = c, lb, ub
        model.row_lower_, model.row_upper_ = lower - const, upper - const
        csc = sp.csc_matrix(A)
        model.a_matrix_.format_ = highspy.MatrixFormat.kColwise
        model.a_matrix_.start_ = csc.indptr
        model.a_matrix_.index_ = csc.indices
        model.a_matrix_.value_ = csc.data
        h.passModel(model)
        self._warm_start(h, N, row_keys, lb, ub, lower - const, upper - const)
        iterations = 0
        for _ in range(MAX_GENERATION_ROUNDS):
            h.run()
            iterations += int(h.getInfo().simplex_iteration_count)
            status = h.getModelStatus()
            if status == highspy.HighsModelStatus.kInfeasible:
                return "infeasible", None, None, iterations, None
            if status != highspy.HighsModelStatus.kOptimal:
                return None
            x = np.asarray(h.getSolution().col_value)
            z = _states(P, Q, x[:N])
            new = self.violated(z, N, tol)
            if not new:
                break
            if len(play) + len(new) > MAX_ROWS:
                self.banded.add(N)
                return None
            play.update(new)
            keys = keys + new
            a, cn, lo, hi = self.sample_rows(new, P, Q, N + 2)
            csr = sp.csr_matrix(a)
            h.addRows(len(new), lo - cn, hi - cn, csr.nnz, csr.indptr[:-1], csr.indices,
                      csr.data)
            row_keys += [("sample",) + key for key in new]
            A, const = np.vstack([A, a]), np.r_[const, cn]
            lower, upper = np.r_[lower, lo], np.r_[upper, hi]
        else:
            self.banded.add(N)
            return None
        self._keep_basis(h, N, row_keys)
        x = _refine(h, A, const, lower, upper, x, lb, ub, tol)
        z = _states(P, Q, x[:N])
        dphi = None
        if derivative and not exact:
            y = np.asarray(h.getSolution().row_dual)
            step = DERIVATIVE_STEP * tf
            (A2, const2, _, _), _, _, _ = self.rows(tf + step, N, keys, used=used)
            drift = (A2 - A) @ x + (const2 - const)
            dphi = float(y @ drift) / step
        return "optimal", x, z, iterations, dphi

    def _keep_basis(self, h, N, row_keys):
        basis = h.getBasis()
        self._basis[N] = (list(basis.col_status), dict(zip(row_keys, basis.row_status,
                                                            strict=True)))

    def _warm_start(self, h, N, row_keys, lb, ub, row_lo, row_hi):
        """Start from the last basis on grid ``N`` (rows new since then basic)."""
        import highspy

        prior = self._basis.get(N)
        if prior is None:
            return
        status = highspy.HighsBasisStatus
        cols, rows = prior
        row_status = [rows.get(key, status.kBasic) for key in row_keys]
        col_status = list(cols)
        if sum(s == status.kBasic for s in col_status + row_status) != len(row_keys):
            return  # rows dropped since (the final conditions kept changed): cold start
        col_status = [_nonbasic_at(s, lo, hi) for s, lo, hi in zip(col_status, lb, ub,
                                                                     strict=True)]
        row_status = [_nonbasic_at(s, lo, hi) for s, lo, hi in zip(row_status, row_lo, row_hi,
                                                                     strict=True)]
        basis = highspy.HighsBasis()
        basis.col_status, basis.row_status = col_status, row_status
        basis.valid = True
        h.setBasis(basis)


def _refine(h, A, const, lower, upper, x, lb, ub, tol):
    """The vertex of HiGHS's final basis, solved again from the rows themselves.

    HiGHS updates its primal values through the pivots and accepts them
    within its feasibility tolerance (at ``N`` in the thousands a final
    row was seen 9e-10 off).  The vertex is where the nonbasic rows sit
    on their bounds: one least-squares step on the basic columns puts them
    there to rounding (1e-15 on the scaled rows).
    """
    import highspy

    status = highspy.HighsBasisStatus
    basis = h.getBasis()
    cols = np.flatnonzero([s == status.kBasic for s in basis.col_status] & (ub > lb))
    at_lower = np.array([s == status.kLower for s in basis.row_status])
    at_upper = np.array([s == status.kUpper for s in basis.row_status])
    rows = np.flatnonzero(at_lower | at_upper)
    if not (cols.size and rows.size):
        return x
    target = np.where(at_lower[rows], lower[rows], upper[rows])
    residual = target - (A[rows] @ x + const[rows])
    step = np.linalg.lstsq(A[np.ix_(rows, cols)], residual, rcond=None)[0]
    refined = x.copy()
    refined[cols] += step
    if np.any(refined < lb - tol) or np.any(refined > ub + tol):
        return x  # (a degenerate vertex: the step would leave the bounds)
    return refined


def _highs():
    """A silent HiGHS instance.

    The core object of :mod:`highspy`, without the Python wrapper's callback
    machinery: the wrapper prints HiGHS's banner on stdout the first time
    (at the C level, past any redirection), which would land in a user's
    notebook or CLI output.
    """
    try:
        from highspy._core import _Highs as Highs
    except ImportError:  # a highspy without that layout: its public class
        from highspy import Highs
    h = Highs()
    h.setOptionValue("output_flag", False)
    return h


def _nonbasic_at(state, lower, upper):
    """A basis status made consistent with the bounds (a nonbasic one at a finite bound)."""
    import highspy

    status = highspy.HighsBasisStatus
    if state == status.kBasic:
        return state
    if state == status.kUpper and np.isfinite(upper):
        return state
    if state == status.kLower and np.isfinite(lower):
        return state
    if np.isfinite(lower):
        return status.kLower
    if np.isfinite(upper):
        return status.kUpper
    return status.kZero
