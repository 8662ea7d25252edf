"""The sampled LP in the paper's condensed form, solved by a warm-started dual simplex.

The paper eliminates the states (Eqs. 7 and 12): with ``z_k = sum_{j<k}
A_d^(k-1-j) B_d w_j + q_k`` every condition on the states is a row over the
inputs.  Here the states are eliminated *within blocks* of ``K ~ sqrt(N)``
samples: the states at the block boundaries (knots) stay variables, tied by
``n`` continuity rows per knot, and a condition at sample ``k`` is a row over
the knot before it and the at most ``K`` inputs since.  Rows then hold
``K + n`` entries instead of up to ``N`` (the paper's form is ``K = N``),
which keeps the simplex's basis sparse where many rows are active (a stuck
phase holds the velocity at its floor for hundreds of samples).

The conditions at every sample (the velocity floor of Eq. 10, the user's
state bounds) are *generated*: the LP starts with the rows that were in play
at the last final time on the same grid (on a new grid, the images of the
coarser grid's), the inputs are propagated, and the rows they violate are
added, until none is.  A relaxation's optimum that meets every row is the
optimum of the whole LP, and a relaxation's reach value bounds the whole
LP's from above, so a final time it rejects is rejected by the whole LP too.
Where the design asks for it (``RestToRestLP.inline_bound_cuts``), the
state-bound points *between* the samples that a relaxation passes
(:func:`ctrlfric._lp.cuts.bound_cuts`) join in the same way, as cut rows
of the grid: near the minimum time only, since their active set shifts with
``t_f`` and every shift costs a pivot per interval of an active arc.
HiGHS's dual simplex (:mod:`highspy`) solves each LP warm from the basis of
the previous LP on the same grid: a few milliseconds at ``N = 400`` against
the banded interior-point LP's 10 to 25 (:mod:`ctrlfric._lp.sampled`), which remains
the fallback (:meth:`CondensedLP.solve` returns None) when the simplex
fails or calls the LP infeasible, its vertex leaves the bounds, or more
than ``MAX_ROW_FRACTION`` of the sample rows are in play.  All but an
infeasible claim hand the grid over for good: on a fine grid with a state
bound held at every sample of an arc, the bases are ill-conditioned at
every ``t_f`` (N = 1600, limits at half the free peaks: HiGHS stopped with
status 'Unknown' after 0.5 s each time, or its refined vertex left the
bounds).

The solution is a vertex, and the basic columns are solved once more from
the rows themselves, so the inputs, propagated through the LP's discrete
model, meet the rows to rounding: the final-state error of a design is
3e-14 to 1.4e-13 of the move length on the paper's designs (the simplex's
own tolerance, 1e-10 on the scaled rows, is the smallest HiGHS accepts).
On a chain whose sampled model grows a state by ``g = max_k |A_d^k|``
(scaled), rounding grows by ``g`` too.

The derivative ``dphi/dt_f`` of the reach value comes from the row duals
(envelope theorem): with the solution fixed, every row's state is written
again from its knot with the model at ``t_f (1 + 1e-7)`` and the row
activities are differenced.
"""

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import splu

from .backends import HIGHS_MIN_TOL
from .cuts import bound_cuts
from .responses import condensed_final_response, impulse_responses

__all__ = ["CondensedLP", "block_length"]

#: rows in play above which a grid is handed to the banded interior-point LP, as a
#: fraction of the sample rows there are (N - 1 of every kind: the velocity floor, each
#: state bound).  Rows hold at most K + n entries, so even all of them keep the simplex
#: faster than the banded LP (1089 floor rows at N = 1600: 0.27 s against 0.39 s)
MAX_ROW_FRACTION = 1.0
#: rounds of row generation in one solve before the grid is handed over (sample rows
#: and, near the minimum time, state-bound cuts: 7 rounds at most on bench_constraints)
MAX_GENERATION_ROUNDS = 16
#: simplex pivots per column and row of a loaded LP above which HiGHS stops (and the
#: grid goes to the banded LP): 1.0 at most on bench_constraints, N = 200 to 1600
ITERATION_LIMIT = 4
#: relative step in t_f of the derivative's difference (as RestToRestLP's)
DERIVATIVE_STEP = 1e-7


def block_length(N):
    """Samples per block of the condensed form: about ``sqrt(N)``, at least 8.

    Examples
    --------
    >>> block_length(48), block_length(400), block_length(1600)
    (8, 20, 40)
    """
    return int(min(N, max(8, round(np.sqrt(N)))))


class _Model:
    """The scaled discrete model at one ``t_f`` in the pieces the rows need.

    ``P[i] = A^i B``, ``power[i] = A^i`` and ``drift[i]`` the response to the
    bias alone after ``i`` steps (``i <= K``); :meth:`final_response` the
    final state as a function of all ``N`` inputs.
    """

    def __init__(self, lp, tf, N, K):
        As, Bs, bias = lp._scaled_model(tf, N)
        self._model = As, Bs, bias
        self.z0 = lp.x0 / lp.state_scale
        n = As.shape[0]
        self.P = impulse_responses(As, Bs, K)
        power = np.empty((K + 1, n, n))
        power[0] = np.eye(n)
        for i in range(K):
            power[i + 1] = As @ power[i]
        self.power = power
        self.drift = np.vstack([np.zeros(n), np.cumsum(impulse_responses(As, bias, K),
                                                       axis=0)])
        self.N, self.K = N, K
        lag = np.arange(K + 1)[:, None] - 1 - np.arange(K)[None, :]  # i - 1 - t
        #: local[i, t] = A^(i-1-t) B for t < i: the response at step i of a block to its
        #: t-th input
        self.local = np.where((lag >= 0)[:, :, None], self.P[np.clip(lag, 0, K - 1)], 0.0)

    def final_response(self, rows):
        """``(G, h)``: the states ``rows`` at step ``N`` are ``G w + h``."""
        As, Bs, bias = self._model
        return condensed_final_response(As, Bs, bias, self.z0, self.N, rows)

    def _forced(self, w):
        """Each block's response to its own inputs, shape ``(blocks, K + 1, n)``."""
        N, K = self.N, self.K
        nb = -(-N // K)
        W = np.zeros(nb * K)
        W[:N] = w
        return np.einsum("itn,bt->bin", self.local, W.reshape(nb, K))

    def block_states(self, w, starts, forced=None):
        """``Z[b, i]``: the state ``i`` steps into block ``b`` from ``starts[b]``."""
        forced = self._forced(w) if forced is None else forced
        return np.einsum("inm,bm->bin", self.power, starts) + forced + self.drift[None]

    def states(self, w):
        """States ``z_0..z_N`` (columns) of the inputs ``w``: block by block, each block
        from the state at its start (sums in the order of the recursion's, no FFT)."""
        N, K = self.N, self.K
        forced = self._forced(w)
        nb = forced.shape[0]
        starts = np.empty((nb, self.z0.size))
        starts[0] = self.z0
        for b in range(1, nb):
            starts[b] = self.power[K] @ starts[b - 1] + forced[b - 1, K] + self.drift[K]
        return sample_states(self.block_states(w, starts, forced), N, K)


def sample_states(Z, N, K):
    """The states ``z_0..z_N`` (columns) of block states ``Z`` (see ``block_states``)."""
    nb = Z.shape[0]
    out = np.empty((Z.shape[2], N + 1))
    out[:, :N] = Z[:, :K].reshape(nb * K, -1)[:N].T
    last = (N - 1) // K
    out[:, N] = Z[last, N - last * K]
    return out


class _Rows:
    """Rows ``lower <= a . x + const <= upper`` in COO form, appended in blocks.

    ``const`` holds the part that moves with ``t_f`` (the free response),
    ``lower`` and ``upper`` do not.
    """

    def __init__(self, ncol):
        self.ncol, self.count = ncol, 0
        self.r, self.c, self.v, self.const, self.lower, self.upper = [], [], [], [], [], []

    def add(self, rows, cols, vals, const, lower, upper):
        m = len(const)
        self.r.append(np.asarray(rows, int) + self.count)
        self.c.append(np.asarray(cols, int))
        self.v.append(np.asarray(vals, float))
        for store, value in ((self.const, const), (self.lower, lower), (self.upper, upper)):
            store.append(np.broadcast_to(np.asarray(value, float), (m,)))
        self.count += m

    def finish(self):
        """``(A, const, lower, upper)`` with ``A`` a CSR matrix."""
        if not self.count:
            z = np.zeros(0)
            return sp.csr_matrix((0, self.ncol)), z, z, z
        A = sp.csr_matrix((np.concatenate(self.v), (np.concatenate(self.r),
                                                    np.concatenate(self.c))),
                          shape=(self.count, self.ncol))
        return (A, np.concatenate(self.const), np.concatenate(self.lower),
                np.concatenate(self.upper))


class CondensedLP:
    """The block-condensed form of a :class:`~ctrlfric._lp.sampled.RestToRestLP`, with row
    generation.

    One object per LP: it keeps, per sample count ``N``, the sample rows in
    play and the last simplex basis, so that the LPs of a minimum-time search
    start warm.  Columns: the ``N`` scaled inputs, the knot states
    (``n`` per block boundary), ``alpha``, ``sigma``.

    Parameters
    ----------
    lp : RestToRestLP
        The LP (model, scaling, bounds, cuts and state bounds).
    """

    def __init__(self, lp):
        self.lp = lp
        self.n = lp.plant.nstates
        #: per N: the sample rows in play, as (kind, k) with kind -1 the velocity floor
        #: and b >= 0 state bound b
        self.working = {}
        #: per N: (column status, row status by row key, basic count) of the last basis
        self._basis = {}
        #: grids handed to the banded LP
        self.banded = set()

    # ------------------------------------------------------------------
    def layout(self, N):
        """``(K, blocks, alpha column, sigma column, columns)`` of grid ``N``."""
        K = block_length(N)
        blocks = -(-N // K)
        alpha = N + (blocks - 1) * self.n
        return K, blocks, alpha, alpha + 1, alpha + 2

    def block_of(self, N, ks):
        """The block of each sample ``ks`` (``N``, the final state, in the last)."""
        K, nb = self.layout(N)[:2]
        return np.where(ks < N, ks // K, nb - 1)

    def _state_rows(self, model, N, S, ks, blocks=None):
        """``S[i] . z_{k_i}`` as COO ``(rows, cols, vals)`` and constants.

        ``z_k`` is written from the knot of its block (``z_0``, a constant, in
        the first) and the inputs since: ``A^i z_knot + sum_t A^t B w_{k-1-t}
        + drift_i``, ``i = k - knot``.  ``blocks`` forces the block (the
        continuity rows write the next knot from the previous one).
        """
        K, nb, _, _, _ = self.layout(N)
        n = self.n
        S = np.atleast_2d(np.asarray(S, float))
        ks = np.asarray(ks, int)
        b = self.block_of(N, ks) if blocks is None else np.asarray(blocks, int)
        i = ks - b * K
        SA = np.einsum("mn,mnp->mp", S, model.power[i])
        const = np.einsum("mn,mn->m", S, model.drift[i])
        first = b == 0
        const[first] += SA[first] @ model.z0
        knot = np.flatnonzero(~first)
        rows = [np.repeat(knot, n)]
        cols = [(N + (b[knot] - 1)[:, None] * n + np.arange(n)).ravel()]
        vals = [SA[knot].ravel()]
        SP = S @ model.P.T  # SP[m, t] = S_m . A^t B
        rr, tt = np.nonzero(np.arange(K)[None, :] < i[:, None])
        rows.append(rr)
        cols.append(ks[rr] - 1 - tt)
        vals.append(SP[rr, tt])
        return np.concatenate(rows), np.concatenate(cols), np.concatenate(vals), const

    def rows(self, tf, N, keys, used=None):
        """The rows at ``tf``: final conditions, cuts, slew rate, continuity, and the
        sample rows ``keys`` (in that order).

        ``used`` forces the final conditions kept (by default those
        :meth:`~ctrlfric._lp.sampled.RestToRestLP.kept_final_rows` keeps).

        Returns
        -------
        (A, const, lower, upper), row_keys, used, model
        """
        lp = self.lp
        K, nb, ia, isg, ncol = self.layout(N)
        model = _Model(lp, tf, N, K)
        rows = _Rows(ncol)
        D = lp.state_scale
        z0, zf = lp.x0 / D, lp.xf / D
        eye = np.eye(self.n)
        # final conditions |z_N - z0 - alpha (zf - z0)| <= sigma + box (Eqs. 5-7)
        fixed = lp.fixed_final
        used = self._final_rows(model, N) if used is None else used
        q = fixed[used]
        m = q.size
        r, c, v, const = self._state_rows(model, N, eye[q], np.full(m, N))
        delta = (zf - z0)[q]
        box = lp.final_box[used]
        for sign in (1.0, -1.0):  # e - sigma <= box and e + sigma >= -box
            rows.add(np.r_[r, np.arange(m), np.arange(m)], np.r_[c, np.full(m, ia),
                                                                 np.full(m, isg)],
                     np.r_[v, -delta, np.full(m, -sign)], const - z0[q],
                     -np.inf if sign > 0 else -box, box if sign > 0 else np.inf)
        row_keys = [("final+", int(i)) for i in used] + [("final-", int(i)) for i in used]
        # cuts (elastic): state_coef . z_k + input_coef w_k + sigma >= bound
        *terms, cut_keys = lp.cut_terms(tf, N, keys=True)
        if cut_keys:
            rows.add(*self.cut_rows(model, N, *terms))
            row_keys += [("cut",) + key for key in cut_keys]
        # slew rate |w_{j+1} - w_j| <= slew / max|u| (ranged rows, two entries each)
        if lp.slew_rate is not None:
            step = lp.slew_rate / lp.input_scale
            j = np.arange(N - 1)
            rows.add(np.r_[j, j], np.r_[j + 1, j], np.r_[np.full(N - 1, 1 / step),
                                                         np.full(N - 1, -1 / step)],
                     np.zeros(N - 1), -1.0, 1.0)
            row_keys += [("slew", int(i)) for i in j]
        # continuity: knot b + 1 = the state reached from knot b over its block
        if nb > 1:
            b = np.repeat(np.arange(nb - 1), self.n)
            state = np.tile(np.arange(self.n), nb - 1)
            r, c, v, const = self._state_rows(model, N, eye[state], (b + 1) * K, blocks=b)
            mk = b.size
            rows.add(np.r_[r, np.arange(mk)], np.r_[c, N + b * self.n + state],
                     np.r_[v, -np.ones(mk)], const, 0.0, 0.0)
            row_keys += [("knot", int(bb), int(s)) for bb, s in zip(b, state, strict=True)]
        if keys:
            rows.add(*self.sample_rows(keys, model, N))
            row_keys += [("sample",) + tuple(key) for key in keys]
        return rows.finish(), row_keys, used, model

    def cut_rows(self, model, N, k, state_coef, input_coef, bound):
        """COO rows, constants and bounds of cut terms (:meth:`RestToRestLP.cut_terms`):
        ``state_coef . z_k + input_coef w_k + sigma >= bound``."""
        isg = self.layout(N)[3]
        r, c, v, const = self._state_rows(model, N, state_coef, k)
        inside = np.flatnonzero(k < N)
        return (np.r_[r, inside, np.arange(k.size)], np.r_[c, k[inside], np.full(k.size, isg)],
                np.r_[v, input_coef[inside], np.ones(k.size)], const, bound, np.inf)

    def sample_rows(self, keys, model, N):
        """COO rows, constants and bounds of the sample rows ``keys``."""
        samples, coef, lower, upper = self._sample_table(keys)
        r, c, v, const = self._state_rows(model, N, coef, samples)
        return r, c, v, const, lower, upper

    def _sample_table(self, keys):
        """Samples, state coefficients, lower and upper bounds of the rows ``keys``."""
        keys = np.asarray(keys, int).reshape(-1, 2)
        kinds = self._sample_kinds()
        which = np.searchsorted(kinds, keys[:, 0])
        coef, lower, upper = (np.array(column)[which] for column in
                              zip(*(self._sample_row(kind) for kind in kinds), strict=True))
        return keys[:, 1], coef, lower, upper

    def _sample_row(self, kind):
        """State coefficients, lower and upper bound (scaled) of a sample row's kind:
        -1 the velocity floor (Eq. 10), ``b >= 0`` state bound ``b``."""
        lp = self.lp
        if kind < 0:
            s = np.zeros(self.n)
            vel = lp.plant.velocity_index
            s[vel] = 1.0
            return s, lp.velocity_floor / lp.state_scale[vel], np.inf
        cb, lo, hi = lp.state_bounds[kind]
        r = lp.bound_scale(kind)
        return cb * lp.state_scale / r, lo / r, hi / r

    def _sample_kinds(self):
        return ([-1] if self.lp.frictional else []) + list(range(len(self.lp.state_bounds)))

    def _final_rows(self, model, N):
        """Positions in ``fixed_final`` of the final conditions kept (as the banded LP)."""
        lp = self.lp
        if not lp.implied_candidates.any():
            return np.arange(lp.fixed_final.size)
        return lp.kept_final_rows(*model.final_response(lp.fixed_final))

    def _columns(self, N, exact):
        """Cost and bounds: scaled inputs (Eqs. 11, 13, 16), knots, alpha, sigma."""
        lp = self.lp
        _, _, ia, isg, ncol = self.layout(N)
        lb, ub = np.full(ncol, -np.inf), np.full(ncol, np.inf)
        lb[:N], ub[:N] = lp.umin / lp.input_scale, lp.umax / lp.input_scale
        if lp.breakaway is not None:
            lb[0] = max(lb[0], lp.breakaway / lp.input_scale)
        c = np.zeros(ncol)
        lb[isg] = 0.0
        if exact:  # alpha = 1: the smallest slack sigma is 0 where the target is reachable
            lb[ia] = ub[ia] = 1.0
            c[isg] = 1.0
        else:
            c[ia] = -1.0
            c[isg] = lp.elastic_penalty
        return c, lb, ub

    # ------------------------------------------------------------------
    def _seed(self, N):
        """Rows in play on a new grid ``N``: the images of the next coarser grid's
        rows that are active in its last basis.

        A row at coarse sample ``k`` maps to the nearest fine sample, and a run
        of consecutive coarse rows to the whole fine run between them (a stuck
        or touching phase keeps its length in time).  Rows in play there but
        inactive (a limit touched at some other t_f) are left to be generated
        again: on bench_constraints they made the first fine LP up to twice as
        large.  A coarser grid handed to the banded LP hands this one over too
        (returns None).
        """
        coarser = [n for n in set(self.working) | self.banded if n < N]
        if not coarser:
            return set()
        Nc = max(coarser)
        if Nc in self.banded:
            return None
        rows, ratio = self.working[Nc], N / Nc
        basis = self._basis.get(Nc)
        if basis is not None:  # the rows active in its last basis (inactive ones only bloat)
            import highspy

            basic = highspy.HighsBasisStatus.kBasic
            rows = {key for key in rows if basis[1].get(("sample",) + key, basic) != basic}
        seed = set()
        for kind, k in rows:
            first = int(round(k * ratio))
            last = int(round((k + 1) * ratio)) if (kind, k + 1) in rows else first
            seed.update((kind, j) for j in range(max(first, 1), min(last, N - 1) + 1))
        return seed

    def _bound_cuts(self, x, z, tf, N, tol, exact):
        """State-bound points between the samples that the relaxation ``x`` (columns;
        ``z`` its scaled states) passes (:func:`ctrlfric._lp.cuts.bound_cuts`),
        where :attr:`RestToRestLP.inline_bound_cuts` asks for them.

        Only on that grid and near the minimum time (an exact LP, or a reach value
        within the band of 1): the cut points' active set shifts with ``t_f``, and
        every shift costs the simplex a pivot per interval.  Not while the
        elastic slack is in use (the reach LP trades the rows against its penalty
        there, and would be cut again and again).  None where it does not check.
        """
        lp = self.lp
        spec = lp.inline_bound_cuts
        _, _, ia, isg, _ = self.layout(N)
        if not lp.state_bounds or spec is None or spec[0] != N or x[isg] > tol:
            return None
        if not exact and abs(x[ia] - 1.0) > spec[1]:
            return None
        return bound_cuts(lp, z * lp.state_scale[:, None], x[:N] * lp.input_scale, N, tf / N)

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
        (status, w, alpha, sigma, z, iterations, dphi_dtf, bounds_checked) or None
            ``status`` 'optimal'; ``w`` the scaled inputs; ``z`` the scaled
            states at the samples (propagated from ``w``); ``dphi_dtf`` when
            asked for (reach form); ``bounds_checked``: the state bounds were
            checked between the samples on this solution (before its vertex
            was solved again, which moves it by rounding) and hold.  None when
            the banded LP is to answer: HiGHS found the LP infeasible or
            failed, its vertex left the bounds, or too many rows are in play
            (the grid is then handed over for good).
        """
        import highspy

        if N in self.banded:
            return None
        limit = MAX_ROW_FRACTION * (N - 1) * len(self._sample_kinds())
        if N not in self.working:
            seed = self._seed(N)
            if seed is None or len(seed) > limit:
                self.banded.add(N)
                return None
            self.working[N] = seed
        lp = self.lp
        tol = max(lp.exact_tol if exact else lp.tol, HIGHS_MIN_TOL)
        play = self.working[N]
        keys = sorted(play)
        (A, const, lower, upper), row_keys, used, model = self.rows(tf, N, keys)
        _, _, ia, isg, ncol = self.layout(N)
        c, lb, ub = self._columns(N, exact)
        h = _load(A, const, lower, upper, c, lb, ub, tol, time_limit)
        # a run from scratch is one that neither starts from a basis nor has rows added
        cold = not self._warm_start(h, N, row_keys, lb, ub)
        iterations = 0
        for _ in range(MAX_GENERATION_ROUNDS):
            h.run()
            iterations += int(h.getInfo().simplex_iteration_count)
            status = h.getModelStatus()
            if status not in (highspy.HighsModelStatus.kOptimal,
                              highspy.HighsModelStatus.kInfeasible) and not cold:
                # HiGHS gave up from the warm basis (status 'Unknown' seen after rows were
                # added on a badly scaled chain): once more from scratch with these rows
                cold = True
                h = _load(A, const, lower, upper, c, lb, ub, tol, time_limit)
                h.run()
                iterations += int(h.getInfo().simplex_iteration_count)
                status = h.getModelStatus()
            if status == highspy.HighsModelStatus.kInfeasible:
                # an infeasible claim is rare (the rows are elastic but for the sample
                # rows) and HiGHS was seen to make it wrongly on an ill-conditioned chain
                # (a six-mass chain the reference LP solves): the banded LP decides
                return None
            if status != highspy.HighsModelStatus.kOptimal:
                # numerical failure from scratch, or the iteration limit: this grid's
                # bases are ill-conditioned (a state bound of relative degree 3 held at
                # every sample of N = 1600, whose sampled inverse grows by 3.7 a sample:
                # 0.5 s a failed solve, an exact one ran 49,000 pivots): banded for good
                self.banded.add(N)
                return None
            cold = False  # rows are added below: a failure after them is retried
            x = np.asarray(h.getSolution().col_value)
            z = model.states(x[:N])
            new = self.violated(z, N, tol)
            cuts = self._bound_cuts(x, z, tf, N, tol, exact)
            checked, cuts = cuts is not None, cuts or []
            if not (new or cuts):
                break
            if len(play) + len(new) > limit:
                self.banded.add(N)
                return None
            added = []
            if new:
                play.update(new)
                added.append((self.sample_rows(new, model, N), [("sample",) + k for k in new]))
            if cuts:  # cuts only remove inputs: the LP's earlier answers stay bounds
                lp.add_cuts(N, tf / N, bounds=cuts)
                lp.inline_cut_rounds += 1
                *terms, names = lp.bound_cut_terms(tf, N, cuts)
                added.append((self.cut_rows(model, N, *terms), [("cut",) + k for k in names]))
            for (r, cc, v, cn, lo, hi), new_keys in added:
                m = len(new_keys)
                lo, hi = (np.broadcast_to(np.asarray(b, float), (m,)) for b in (lo, hi))
                block = sp.csr_matrix((v, (r, cc)), shape=(m, ncol))
                h.addRows(m, lo - cn, hi - cn, block.nnz, block.indptr[:-1], block.indices,
                          block.data)
                row_keys += new_keys
                A = sp.vstack([A, block], format="csr")
                const, lower, upper = np.r_[const, cn], np.r_[lower, lo], np.r_[upper, hi]
        else:
            self.banded.add(N)
            return None
        basis = h.getBasis()
        self._keep_basis(basis, N, row_keys)
        # the rows met to rounding: the continuity rows, held to the simplex's tolerance,
        # would otherwise let the knots drift from the propagated inputs (1e-7 seen).  A
        # basis whose vertex leaves the bounds was accepted by HiGHS only within its
        # tolerance (an ill-conditioned chain, 6e-4 seen): the banded LP answers instead
        x = _refine(basis, A, const, lower, upper, x, lb, ub, tol)
        if x is None:  # so will the bases at the next t_f be: banded for good
            self.banded.add(N)
            return None
        z = model.states(x[:N])
        dphi = None
        if derivative and not exact:
            y = np.asarray(h.getSolution().row_dual)
            step = DERIVATIVE_STEP * tf
            dphi = float(y @ self._drift(tf, step, N, x, model, row_keys)) / step
        return "optimal", x[:N], x[ia], x[isg], z, iterations, dphi, checked

    def _drift(self, tf, step, N, x, model, row_keys):
        """Change of every row's activity (rows in the order of ``row_keys``) when
        ``t_f`` moves by ``step`` with the columns ``x`` fixed: each row's state written
        from its knot, as the row does, with the model at both times."""
        lp = self.lp
        K, nb, ia, isg, ncol = self.layout(N)
        n = self.n
        moved = _Model(lp, tf + step, N, K)
        w = x[:N]
        starts = np.vstack([model.z0, x[N:ia].reshape(nb - 1, n)])
        Z0, Z1 = model.block_states(w, starts), moved.block_states(w, starts)

        def change(k, coef):  # of coef . z_k, the states at samples k from their knots
            b = self.block_of(N, k)
            return np.einsum("ij,ij->i", coef, Z1[b, k - b * K] - Z0[b, k - b * K])

        where = {}  # positions of each kind of row
        for i, key in enumerate(row_keys):
            where.setdefault(key[0], []).append(i)
        out = np.zeros(len(row_keys))
        for sign in ("final+", "final-"):  # z_N's fixed states: alpha and sigma are fixed
            if sign in where:
                q = lp.fixed_final[[row_keys[i][1] for i in where[sign]]]
                out[where[sign]] = change(np.full(q.size, N), np.eye(n)[q])
        if "cut" in where:  # every cut the LP has now, by key, at both times
            k, s0, g0, bound0, names = lp.cut_terms(tf, N, keys=True)
            _, s1, g1, bound1 = lp.cut_terms(tf + step, N)
            index = {("cut",) + name: j for j, name in enumerate(names)}
            j = np.array([index[row_keys[i]] for i in where["cut"]])
            k, wk = k[j], np.where(k[j] < N, w[np.minimum(k[j], N - 1)], 0.0)
            b = self.block_of(N, k)
            z0, z1 = Z0[b, k - b * K], Z1[b, k - b * K]
            out[where["cut"]] = (np.einsum("ij,ij->i", s1[j], z1) + g1[j] * wk
                                 - np.einsum("ij,ij->i", s0[j], z0) - g0[j] * wk
                                 - (bound1[j] - bound0[j]))  # (the bias f_c moves it)
        if "knot" in where:  # continuity: the next knot as reached over its block
            b, state = np.array([row_keys[i][1:] for i in where["knot"]]).T
            out[where["knot"]] = Z1[b, K, state] - Z0[b, K, state]
        if "sample" in where:
            samples, coef, _, _ = self._sample_table([row_keys[i][1:] for i in where["sample"]])
            out[where["sample"]] = change(samples, coef)
        return out  # slew rows: inputs only, no change

    def _keep_basis(self, basis, N, row_keys):
        import highspy

        cols, rows = list(basis.col_status), list(basis.row_status)
        kBasic = highspy.HighsBasisStatus.kBasic
        basic = cols.count(kBasic) + rows.count(kBasic)
        self._basis[N] = (cols, dict(zip(row_keys, rows, strict=True)), basic)

    def _warm_start(self, h, N, row_keys, lb, ub):
        """Start from the last basis on grid ``N`` (rows new since then basic); True
        where it did."""
        import highspy

        prior = self._basis.get(N)
        if prior is None:
            return False
        status = highspy.HighsBasisStatus
        cols, rows, basic = prior
        row_status = [rows.get(key, status.kBasic) for key in row_keys]
        kept = sum(key in rows for key in row_keys)
        new_rows = len(row_keys) - kept
        if kept != len(rows) or basic + new_rows != len(row_keys):
            # rows dropped since (the final conditions kept changed, or breakaway rows
            # became sliding ones): cold
            return False
        # a row keeps its kind of bounds, an input its box: only alpha's change (free in
        # the reach form, fixed at 1 in the exact one)
        col_status = list(cols)
        ia = self.layout(N)[2]
        col_status[ia] = _nonbasic_at(col_status[ia], lb[ia], ub[ia])
        basis = highspy.HighsBasis()
        basis.col_status, basis.row_status = col_status, row_status
        basis.valid = True
        h.setBasis(basis)
        return True


def _load(A, const, lower, upper, c, lb, ub, tol, time_limit):
    """A HiGHS instance holding ``min c.x`` over ``lower <= A x + const <= upper`` and
    ``lb <= x <= ub`` (no presolve, no scaling: the rows are scaled already)."""
    h = _highs()
    h.setOptionValue("presolve", "off")
    h.setOptionValue("threads", 1)  # sweeps run designs in parallel processes
    h.setOptionValue("simplex_scale_strategy", 0)
    # Devex pricing: on the constrained designs of bench_constraints it takes 10-25 % less
    # simplex time than HiGHS's default choice (steepest edge), the same on the paper's
    h.setOptionValue("simplex_dual_edge_weight_strategy", 1)
    # a struggling simplex stops instead of running on (49,000 pivots, 18 s, seen on an
    # ill-conditioned grid): no solve on bench_constraints takes more than 1.0 a column
    # and row
    h.setOptionValue("simplex_iteration_limit", int(ITERATION_LIMIT * (c.size + A.shape[0])))
    h.setOptionValue("primal_feasibility_tolerance", tol)
    h.setOptionValue("dual_feasibility_tolerance", tol)
    if time_limit is not None:
        h.setOptionValue("time_limit", float(time_limit))
    _pass_model(h, A, lower - const, upper - const, c, lb, ub)
    return h


def _pass_model(h, A, row_lower, row_upper, c, lb, ub):
    """Hand HiGHS the LP as arrays: 0.35 ms at N = 400, where filling a ``HighsLp``
    field by field costs 1.4 ms (that is the fallback)."""
    import highspy

    rowwise = highspy.MatrixFormat.kRowwise
    try:
        status = h.passModel(c.size, A.shape[0], A.nnz, int(rowwise),
                             int(highspy.ObjSense.kMinimize), 0.0, c, lb, ub, row_lower,
                             row_upper, A.indptr, A.indices, A.data, np.zeros(c.size, np.int32))
        if status == highspy.HighsStatus.kOk:
            return
    except TypeError:  # a highspy without the array form
        pass
    model = highspy.HighsLp()
    model.num_col_, model.num_row_ = c.size, A.shape[0]
    model.col_cost_, model.col_lower_, model.col_upper_ = c, lb, ub
    model.row_lower_, model.row_upper_ = row_lower, row_upper
    model.a_matrix_.format_ = rowwise
    model.a_matrix_.start_ = A.indptr
    model.a_matrix_.index_ = A.indices
    model.a_matrix_.value_ = A.data
    h.passModel(model)


def _refine(basis, A, const, lower, upper, x, lb, ub, tol):
    """The vertex of HiGHS's final basis, solved again from the rows themselves.

    HiGHS updates its primal values through the pivots and accepts them
    within its feasibility tolerance (at ``N`` in the thousands a final
    row was seen 9e-10 off).  The vertex is where the nonbasic rows sit on
    their bounds and the nonbasic columns on theirs: one sparse solve for
    the basic columns puts the rows there to rounding.  The step is kept
    only where it stays within the bounds.

    Returns
    -------
    ndarray or None
        The refined columns; None when the basis's vertex is singular or
        leaves the bounds (HiGHS's answer holds only within its tolerance).
    """
    import highspy

    status = highspy.HighsBasisStatus
    col_status = np.array([int(s) for s in basis.col_status])
    row_status = np.array([int(s) for s in basis.row_status])
    cols = np.flatnonzero(col_status == int(status.kBasic))
    at_lower = row_status == int(status.kLower)
    at_upper = row_status == int(status.kUpper)
    rows = np.flatnonzero(at_lower | at_upper)
    if not (cols.size and rows.size):
        return x  # a vertex of bounds alone: nothing to solve
    if cols.size != rows.size:
        return None
    target = np.where(at_lower[rows], lower[rows], upper[rows])
    residual = target - (A[rows] @ x + const[rows])
    try:
        step = splu(sp.csc_matrix(A[rows][:, cols])).solve(residual)
    except RuntimeError:  # singular
        return None
    refined = x.copy()
    refined[cols] += step
    fixed = lb == ub
    refined[fixed] = lb[fixed]
    if not np.all(np.isfinite(refined)) or np.any(refined < lb - tol) or \
            np.any(refined > ub + tol):
        return None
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
