"""The sampled LP in the paper's condensed form, in blocks, its sample rows generated.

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
coarser grid's), and the rows the solution violates are added until none is
(``ctrlfric._lp.backends.dual_simplex``, which solves this form; the
:class:`CondensedLP` keeps, per grid, the rows in play, the last basis and
whether the grid was handed to the banded form).

The derivative ``dphi/dt_f`` of the reach value comes from the row duals
(envelope theorem): with the solution fixed, every row's state is written
again from its knot with the model at ``t_f (1 + 1e-7)`` and the row
activities are differenced (:meth:`CondensedLP.drift`).  On a chain whose
sampled model grows a state by ``g = max_k |A_d^k|`` (scaled), rounding grows
by ``g`` too.
"""

import numpy as np
import scipy.sparse as sp

from .cuts import bound_cuts
from .responses import condensed_final_response, impulse_responses
from .rows import final_conditions, input_bounds, sample_rows, slew_rows

__all__ = ["CondensedLP", "block_length"]

#: blocks of at most this many samples keep a table of the powers ``A^0..A^K``
POWER_TABLE_SAMPLES = 256



def block_length(N, nstates=0):
    """Samples per block of the condensed form: about ``sqrt(N)``, at least 8 and at
    least the number of states.

    A block of ``K`` samples costs ``n`` knot columns and ``n`` continuity rows of
    ``K + n`` entries, and each sample row in play has ``K + n`` entries: with ``r``
    rows in play (up to ``N``, a stuck phase's velocity floor) the LP holds about
    ``(N / K) n (K + n) + r (K + n)`` entries, least near ``K = n`` when many
    rows are in play and towards ``K = N`` when few are.  ``sqrt(N)`` served the
    paper's plants (``n <= 6``); a chain of 30 masses (60 states) at ``N = 400``
    with ``K = 20`` had three times more knot columns than inputs, and HiGHS
    ran into its iteration limit.

    Examples
    --------
    >>> block_length(48), block_length(400), block_length(1600), block_length(400, 60)
    (8, 20, 40, 60)
    """
    return int(min(N, max(8, round(np.sqrt(N)), nstates)))


class _Model:
    """The scaled discrete model at one ``t_f`` in the pieces the rows need.

    ``P[i] = A^i B`` and ``drift[i]`` the response to the bias alone after ``i``
    steps (``i <= K``); :meth:`row_powers` the rows ``S A^i``;
    :meth:`final_response` the final state as a function of all ``N`` inputs.
    Nothing of size ``K^2`` or ``K n^2`` is held where a block is long (a plant
    without conditions at the samples is one block of ``N``).
    """

    def __init__(self, lp, tf, N, K):
        As, Bs, bias = lp.scaled_model(tf, N)
        self._model = As, Bs, bias
        self.z0 = lp.x0 / lp.state_scale
        n = As.shape[0]
        self.P = impulse_responses(As, Bs, K)
        self.drift = np.vstack([np.zeros(n), np.cumsum(impulse_responses(As, bias, K),
                                                       axis=0)])
        self.N, self.K = N, K
        self._power = self._local = None

    def row_powers(self, S, i):
        """``S[m] A^(i[m])`` for every row ``m`` (``0 <= i <= K``), shape ``S.shape``.

        From a table of ``A^0..A^K`` on short blocks, by powers of the few
        distinct ``i`` on long ones.
        """
        As = self._model[0]
        i = np.asarray(i, int)
        if self.K <= POWER_TABLE_SAMPLES:
            return np.einsum("mn,mnp->mp", S, self._powers()[i])
        out = np.empty_like(S, dtype=float)
        for j in np.unique(i):
            at = i == j
            out[at] = S[at] @ np.linalg.matrix_power(As, int(j))
        return out

    def final_response(self, rows):
        """``(G, h)``: the states ``rows`` at step ``N`` are ``G w + h``."""
        As, Bs, bias = self._model
        return condensed_final_response(As, Bs, bias, self.z0, self.N, rows)

    def _powers(self):
        """``power[i] = A^i``, ``i = 0..K`` (a short block's table), made on first use."""
        if self._power is None:
            As = self._model[0]
            power = np.empty((self.K + 1,) + As.shape)
            power[0] = np.eye(As.shape[0])
            for j in range(self.K):
                power[j + 1] = As @ power[j]
            self._power = power
        return self._power

    def _table(self):
        """``(power, local)`` of a short block: :meth:`_powers` and ``local[i, t] =
        A^(i-1-t) B`` for ``t < i`` (the response at step ``i`` of a block to its
        ``t``-th input), made on first use."""
        if self._local is None:
            K = self.K
            lag = np.arange(K + 1)[:, None] - 1 - np.arange(K)[None, :]  # i - 1 - t
            self._local = np.where((lag >= 0)[:, :, None], self.P[np.clip(lag, 0, K - 1)],
                                   0.0)
        return self._powers(), self._local

    def _blocked(self, w, blocks):
        """The inputs ``w`` padded with zeros to ``blocks`` blocks, shape ``(blocks, K)``."""
        W = np.zeros(blocks * self.K)
        W[:self.N] = w
        return W.reshape(blocks, self.K)

    def block_states(self, w, starts):
        """``Z[b, i]``: the state ``i`` steps into block ``b`` from ``starts[b]``
        (shape ``(blocks, K + 1, n)``).

        Short blocks from the tables of :meth:`_table` (sums in the order of the
        recursion's, no FFT), long ones by the recursion itself, all blocks at once.
        """
        As, Bs, bias = self._model
        K = self.K
        nb = starts.shape[0]
        W = self._blocked(w, nb)
        if K <= POWER_TABLE_SAMPLES:
            power, local = self._table()
            return (np.einsum("inm,bm->bin", power, starts)
                    + np.einsum("itn,bt->bin", local, W) + self.drift[None])
        Z = np.empty((nb, K + 1, starts.shape[1]))
        Z[:, 0] = starts
        for i in range(K):
            Z[:, i + 1] = Z[:, i] @ As.T + W[:, i, None] * Bs + bias
        return Z

    def states(self, w):
        """States ``z_0..z_N`` (columns) of the inputs ``w``: block by block, each block
        from the state reached at the end of the one before."""
        N, K = self.N, self.K
        nb = -(-N // K)
        starts = np.empty((nb, self.z0.size))
        starts[0] = self.z0
        if nb > 1:  # (a long block is the only one: the plant without sample rows)
            power, local = self._table()
            ends = self._blocked(w, nb) @ local[K]  # each block's forced end state
            for b in range(1, nb):
                starts[b] = power[K] @ starts[b - 1] + ends[b - 1] + self.drift[K]
        return sample_states(self.block_states(w, starts), N, K)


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
    """The block-condensed form of a ``ctrlfric._lp.sampled.RestToRestLP``, with row
    generation.

    One object per LP, holding no state of its own (the rows in play and the
    bases are the dual simplex's, ``ctrlfric._lp.backends.dual_simplex.SimplexState``).
    Columns: the ``N`` scaled inputs, the knot states (``n`` per block
    boundary), ``alpha``, ``sigma``.

    Parameters
    ----------
    lp : RestToRestLP
        The LP (model, scaling, bounds, cuts and state bounds).
    """

    def __init__(self, lp):
        self.lp = lp
        self.n = lp.plant.nstates
        mix = lp.final_mix
        #: the knots' coordinates: ``q = W z`` in the plant's modes where the final
        #: conditions are (``ctrlfric._lp.modal``), and ``W^-1``; None: ``q = z``
        self.knot_basis = None if mix is None else (mix, np.linalg.inv(mix))
        #: the kinds of sample rows (``ctrlfric._lp.rows.sample_rows``)
        self.catalogue = sample_rows(lp)

    # ------------------------------------------------------------------
    def layout(self, N):
        """``(K, blocks, alpha column, sigma column, columns)`` of grid ``N``."""
        # no condition at the samples: nothing is gained by knots (the final rows are
        # the LP; with knots, a 50-mass chain's bases failed), the paper's one block
        K = block_length(N, self.n) if self.catalogue else N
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
        SA = model.row_powers(S, i)
        const = np.einsum("mn,mn->m", S, model.drift[i])
        first = b == 0
        const[first] += SA[first] @ model.z0
        knot = np.flatnonzero(~first)
        if self.knot_basis is not None:  # the knot variables are q = W z
            SA[knot] = SA[knot] @ self.knot_basis[1]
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
        ``ctrlfric._lp.sampled.RestToRestLP.kept_final_rows`` keeps).

        Returns
        -------
        (A, const, lower, upper), row_keys, used, model
        """
        lp = self.lp
        K, nb, ia, isg, ncol = self.layout(N)
        model = _Model(lp, tf, N, K)
        rows = _Rows(ncol)
        eye = np.eye(self.n)
        # final conditions |z_N - z0 - alpha (zf - z0)| <= sigma + box (Eqs. 5-7)
        used = self._final_rows(model, N) if used is None else used
        final = final_conditions(lp, used, tf, N)
        m, box = final.states.size, final.box
        r, c, v, const = self._state_rows(model, N, final.coef, np.full(m, N))
        for sign in (1.0, -1.0):  # e - sigma <= box and e + sigma >= -box
            rows.add(np.r_[r, np.arange(m), np.arange(m)], np.r_[c, np.full(m, ia),
                                                                 np.full(m, isg)],
                     np.r_[v, -final.delta, np.full(m, -sign)], const - final.z0,
                     -np.inf if sign > 0 else -box, box if sign > 0 else np.inf)
        row_keys = [("final+", int(i)) for i in used] + [("final-", int(i)) for i in used]
        # cuts (elastic): state_coef . z_k + input_coef w_k + sigma >= bound
        *terms, cut_keys = lp.cut_terms(tf, N, keys=True)
        if cut_keys:
            rows.add(*self.cut_rows(model, N, *terms))
            row_keys += [("cut",) + key for key in cut_keys]
        # slew rate |w_{j+1} - w_j| <= slew / max|u| (ranged rows, two entries each)
        slew = slew_rows(lp)
        if slew is not None:
            j = np.arange(N - 1)
            rows.add(np.r_[j, j], np.r_[j + 1, j], np.r_[np.full(N - 1, slew.scale),
                                                         np.full(N - 1, -slew.scale)],
                     np.zeros(N - 1), -1.0, 1.0)
            row_keys += [("slew", int(i)) for i in j]
        # continuity: knot b + 1 = the state reached from knot b over its block
        if nb > 1:
            b = np.repeat(np.arange(nb - 1), self.n)
            state = np.tile(np.arange(self.n), nb - 1)
            knot_rows = eye if self.knot_basis is None else self.knot_basis[0]
            r, c, v, const = self._state_rows(model, N, knot_rows[state], (b + 1) * K,
                                              blocks=b)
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
        """Samples, state coefficients, lower and upper bounds of the rows ``keys``
        (``(kind, k)``: the row of kind ``kind`` of the catalogue at sample ``k``)."""
        keys = np.asarray(keys, int).reshape(-1, 2)
        kinds = self.sample_kinds()
        which = np.searchsorted(kinds, keys[:, 0])
        coef = np.array([row.coef for row in self.catalogue])[which]
        lower = np.array([row.lower for row in self.catalogue])[which]
        upper = np.array([row.upper for row in self.catalogue])[which]
        return keys[:, 1], coef, lower, upper

    def sample_kinds(self):
        """Keys of the sample rows' kinds, ascending (``ctrlfric._lp.rows.sample_rows``)."""
        return [row.key for row in self.catalogue]

    def _final_rows(self, model, N):
        """Positions in ``fixed_final`` of the final conditions kept (as the banded LP)."""
        lp = self.lp
        if not lp.implied_candidates.any():
            return np.arange(lp.fixed_final.size)
        return lp.kept_final_rows(*model.final_response(lp.fixed_final))

    def columns(self, N, exact):
        """Cost and bounds: scaled inputs (Eqs. 11, 13, 16), knots, alpha, sigma."""
        lp = self.lp
        _, _, ia, isg, ncol = self.layout(N)
        lb, ub = np.full(ncol, -np.inf), np.full(ncol, np.inf)
        lb[:N], ub[:N] = input_bounds(lp, N)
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
    def bound_cuts_of(self, x, z, tf, N, tol, exact):
        """State-bound points between the samples that the relaxation ``x`` (columns;
        ``z`` its scaled states) passes (``ctrlfric._lp.cuts.bound_cuts``),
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

    def violated(self, z, N, tol, play=()):
        """Sample rows ``(kind, k)`` not in ``play`` that the scaled states ``z`` violate
        by more than ``tol``."""
        found = []
        for row in self.catalogue:
            values = row.coef @ z[:, 1:N]
            bad = np.flatnonzero((values < row.lower - tol) | (values > row.upper + tol)) + 1
            found += [(row.key, int(k)) for k in bad if (row.key, int(k)) not in play]
        return found

    def drift(self, tf, step, N, x, model, row_keys):
        """Change of every row's activity (rows in the order of ``row_keys``) when
        ``t_f`` moves by ``step`` with the columns ``x`` fixed: each row's state written
        from its knot, as the row does, with the model at both times."""
        lp = self.lp
        K, nb, ia, isg, ncol = self.layout(N)
        n = self.n
        moved = _Model(lp, tf + step, N, K)
        w = x[:N]
        knots = x[N:ia].reshape(nb - 1, n)
        if self.knot_basis is not None:
            knots = knots @ self.knot_basis[1].T
        starts = np.vstack([model.z0, knots])
        Z0, Z1 = model.block_states(w, starts), moved.block_states(w, starts)

        def change(k, coef):  # of coef . z_k, the states at samples k from their knots
            b = self.block_of(N, k)
            return np.einsum("ij,ij->i", coef, Z1[b, k - b * K] - Z0[b, k - b * K])

        where = {}  # positions of each kind of row
        for i, key in enumerate(row_keys):
            where.setdefault(key[0], []).append(i)
        out = np.zeros(len(row_keys))
        final = None
        for sign in ("final+", "final-"):  # z_N's fixed states: alpha and sigma are fixed
            if sign in where:
                used = [row_keys[i][1] for i in where[sign]]
                final = final or final_conditions(lp, used)
                out[where[sign]] = change(np.full(len(used), N), final.coef)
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
            moved_by = Z1[b, K] - Z0[b, K]
            out[where["knot"]] = (moved_by[np.arange(b.size), state] if self.knot_basis is None
                                  else np.einsum("ij,ij->i", self.knot_basis[0][state],
                                                 moved_by))
        if "sample" in where:
            samples, coef, _, _ = self._sample_table([row_keys[i][1:] for i in where["sample"]])
            out[where["sample"]] = change(samples, coef)
        return out  # slew rows: inputs only, no change
