"""The banded form of the sampled LP: the states as variables, the constraint matrix banded.

For a fixed final time ``t_f`` and ``N`` samples the LP of
``ctrlfric._lp.sampled.RestToRestLP`` is written with the tracked states
``z_2..z_{N+1}`` as variables besides the inputs, ``alpha`` and ``sigma``:

* dynamics ``z_{k+1} = A_s z_k + B_s w_k + bias`` as equality rows (Eq. 4);
* the final conditions (Eqs. 5-7) as elastic rows ``|e| <= sigma + box`` with
  the error ``e`` a variable, so that the dense condensed rows of the states
  the LP does not track are equalities (the same central path as inequalities
  on the rows themselves, and better-conditioned steps);
* the rows of ``ctrlfric._lp.rows`` (a one-state sample row is a bound of
  its variables), and the cut rows of
  ``ctrlfric._lp.sampled.RestToRestLP.cut_terms``.

The constraint matrix is then banded and sparse, the velocity constraints are
simple bounds, and an interior-point solver's work grows linearly with ``N``
(``ctrlfric._lp.backends.clarabel``).  ``dphi/dt_f`` of the reach form
comes from the marginals (envelope theorem): with the solution and the
marginals fixed, the assembled rows are differenced in ``t_f``.
"""

import numpy as np
import scipy.sparse as sp

from .backends.standard_form import LinearProgram
from .responses import condensed_final_response, propagate
from .rows import final_conditions, input_bounds, reach_derivative, sample_rows, slew_rows

__all__ = ["BandedForm"]


class BandedForm:
    """The banded form of a ``ctrlfric._lp.sampled.RestToRestLP`` (see the module
    notes); it keeps the sparsity pattern of the dynamics rows per ``N``.

    Parameters
    ----------
    lp : RestToRestLP
    """

    def __init__(self, lp):
        self.lp = lp
        self._pattern = {}

    def _dynamics_pattern(self, N):
        """Row/column indices of the dynamics equality block (cached per N)."""
        if N in self._pattern:
            return self._pattern[N]
        nv = self.lp.tracked.size
        nz = nv * N
        ident = np.arange(nz)
        blk = np.arange(1, N)  # row blocks with a previous-state term
        ii, jj = np.meshgrid(np.arange(nv), np.arange(nv), indexing="ij")
        a_rows = (blk[:, None, None] * nv + ii[None]).ravel()
        a_cols = ((blk[:, None, None] - 1) * nv + jj[None]).ravel()
        b_rows = np.arange(nz)
        b_cols = nz + np.repeat(np.arange(N), nv)
        rows = np.concatenate([ident, a_rows, b_rows])
        cols = np.concatenate([ident, a_cols, b_cols])
        self._pattern[N] = (rows, cols)
        return rows, cols

    def _final_rows(self, As, Bs, bias, z0, zf, N, nvar, used=None):
        """Final values of the fixed states as ``F @ vars + h`` (scaled).

        Tracked states are the last block of state variables; condensed ones
        are ``E (As^N z0 + sum_k As^(N-1-k) (Bs u_k + bias))``.  Condensed
        conditions implied by the others are dropped (see
        :func:`implied_rows`).  Returns ``F``, ``h`` and the positions in
        ``fixed_final`` of the rows kept.
        """
        fixed = self.lp.fixed_final
        nv = self.lp.tracked.size
        nz = nv * N
        in_tracked = np.isin(fixed, self.lp.tracked)
        keep = used
        used = np.arange(fixed.size)
        h = np.zeros(fixed.size)
        G = None
        if not in_tracked.all():
            G, h = condensed_final_response(As, Bs, bias, z0, N, fixed)
            if keep is None:
                used = self.lp.kept_final_rows(G, h)
            else:  # the same rows as an earlier build (the derivative's moved LP)
                used = np.asarray(keep)
        ft = np.flatnonzero(in_tracked[used])
        position = np.searchsorted(self.lp.tracked, fixed[used][ft])
        F = sp.csr_matrix((np.ones(ft.size), (ft, nz - nv + position)),
                          shape=(used.size, nvar))
        fc = np.flatnonzero(~in_tracked[used])
        if fc.size:
            rows = np.repeat(fc, N)
            cols = np.tile(nz + np.arange(N), fc.size)
            F = F + sp.csr_matrix((G[used][fc].ravel(), (rows, cols)), shape=(used.size, nvar))
        hu = h[used].copy()
        hu[ft] = 0.0
        return F, hu, used

    def build(self, tf, N, exact=False, final_rows=None, free_rows=None):
        """Assemble the scaled LP at final time ``tf`` with ``N`` samples.

        ``final_rows`` forces the final conditions kept (by default those
        that :func:`implied_rows` does not drop), ``free_rows`` those of them
        left free (by default the modes no input moves enough to matter,
        ``rows.final_conditions``): a free condition keeps its error variable
        but no ``|e| <= sigma + box`` rows (an infinite right-hand side, which
        HiGHS refuses and which cost Clarabel its convergence on 50-mass chains).
        """
        V = self.lp.tracked
        nv = V.size
        nz = nv * N
        nvar = nz + N + 2  # tracked states x_2..x_{N+1}, inputs, alpha, sigma (then e)
        As, Bs, bias = self.lp.scaled_model(tf, N)
        D = self.lp.state_scale
        z0 = self.lp.x0 / D
        zf = self.lp.xf / D
        Avv = As[np.ix_(V, V)]
        rows, cols = self._dynamics_pattern(N)
        data = np.concatenate([np.ones(nz), np.tile(-Avv.ravel(), N - 1), np.tile(-Bs[V], N)])
        b_dyn = np.tile(bias[V], N)
        b_dyn[:nv] += As[V] @ z0
        F, h, used = self._final_rows(As, Bs, bias, z0, zf, N, nvar, used=final_rows)
        final = final_conditions(self.lp, used, tf, N)
        if final.mix is not None:  # the conditions in the plant's modes (rows.final_conditions)
            F, h = sp.csr_matrix(sp.csr_matrix(final.mix) @ F), final.mix @ h
        box, delta = final.box, final.delta
        free = np.isinf(box) if free_rows is None else np.asarray(free_rows, dtype=bool)
        lb = np.full(nvar, -np.inf)
        ub = np.full(nvar, np.inf)
        lb[nz:nz + N], ub[nz:nz + N] = input_bounds(self.lp, N)
        for row in sample_rows(self.lp):  # one-state rows: bounds of its variables at 1..N-1
            if row.state is not None:
                low, high = row.state_bounds()
                idx = np.arange(N - 1) * nv + int(np.searchsorted(V, row.state))
                lb[idx] = np.maximum(lb[idx], low)
                ub[idx] = np.minimum(ub[idx], high)
        lb[nz + N + 1] = 0.0
        # elastic final-state rows: final - z0 - alpha (zf - z0) = e with |e| <= sigma + box.
        # The error e is a variable so that the (dense) condensed rows are equalities:
        # same central path as inequalities on the rows themselves, better-conditioned steps
        nf = final.states.size
        fr = np.arange(nf)
        ncol = nvar + nf
        Fc = F.tocoo()
        A_eq = _from_triplets([(rows, cols, data), (nz + Fc.row, Fc.col, Fc.data),
                               (nz + fr, np.full(nf, nz + N), -delta),
                               (nz + fr, nvar + fr, -np.ones(nf))], nz + nf, ncol)
        b_eq = np.concatenate([b_dyn, final.z0 - h])
        # |e| <= sigma + box: e - sigma <= box and -e - sigma <= box (held conditions only)
        held = np.flatnonzero(~free)
        nh, hr = held.size, np.arange(held.size)
        parts = [(np.r_[hr, hr], np.r_[np.full(nh, nz + N + 1), nvar + held],
                  np.r_[-np.ones(nh), np.ones(nh)]),
                 (nh + np.r_[hr, hr], np.r_[np.full(nh, nz + N + 1), nvar + held],
                  -np.ones(2 * nh))]
        b_ub = [box[held], box[held]]
        cut = self._cut_rows(tf, N, nvar)
        if cut is not None:
            Cc = cut[0].tocoo()
            parts.append((2 * nh + Cc.row, Cc.col, Cc.data))
            b_ub.append(cut[1])
        b_ub = np.concatenate(b_ub)
        A_ub = _from_triplets(parts, b_ub.size, ncol)
        lb = np.concatenate([lb, np.full(nf, -np.inf)])
        ub = np.concatenate([ub, np.full(nf, np.inf)])
        c = np.zeros(nvar + nf)
        if exact:  # alpha = 1: the smallest slack sigma is 0 where the target is reachable
            lb[nz + N] = ub[nz + N] = 1.0
            c[nz + N + 1] = 1.0
        else:
            c[nz + N] = -1.0
            c[nz + N + 1] = self.lp.elastic_penalty
        return LinearProgram(c=c, A_eq=A_eq, b_eq=b_eq, A_ub=A_ub, b_ub=b_ub, lb=lb, ub=ub,
                             final_rows=used, free_rows=free)

    def _cut_rows(self, tf, N, nvar):
        """Elastic inequality rows ``A x <= b`` beyond the paper's (scaled), or None.

        The cuts at ``N`` (:meth:`cut_terms`), the state bounds at the samples
        and the slew-rate rows, on the banded LP's variables.
        """
        if not (self.lp.cuts.get(N) or self.lp.state_bounds or self.lp.slew_rate is not None):
            return None
        V, D = self.lp.tracked, self.lp.state_scale
        nv, nz = V.size, V.size * N
        k, state_coef, input_coef, bound = self.lp.cut_terms(tf, N)
        m = k.size
        # state_coef . z_k + input_coef w_k + sigma >= bound, written as -(...) <= -bound
        inner = np.flatnonzero(k > 0)
        rows = np.r_[np.repeat(inner, nv), np.arange(m), np.arange(m)]
        cols = np.r_[((k[inner] - 1)[:, None] * nv + np.arange(nv)).ravel(), nz + k,
                     np.full(m, nz + N + 1)]
        vals = np.r_[-state_coef[inner][:, V].ravel(), -input_coef, -np.ones(m)]
        const = np.where(k == 0, state_coef @ (self.lp.x0 / D), 0.0)
        A = sp.csr_matrix((vals, (rows, cols)), shape=(m, nvar))
        blocks, rhs = [A], [const - bound]
        for block, bound in self._path_rows(N, nvar):
            blocks.append(block)
            rhs.append(bound)
        return sp.vstack(blocks, format="csr"), np.concatenate(rhs)

    def _path_rows(self, N, nvar):
        """Rows of the state bounds at samples ``1..N-1`` and of the slew rate (scaled,
        hard: a sampled trajectory at rest or in steady motion meets them, and a slack
        column shared by thousands of rows would slow the factorisation)."""
        V = self.lp.tracked
        nv, nz = V.size, V.size * N
        k = np.arange(1, N)
        for row in sample_rows(self.lp):
            if row.state is not None:
                continue  # variable bounds (build)
            rows = np.repeat(np.arange(N - 1), nv)
            cols = ((k - 1)[:, None] * nv + np.arange(nv)[None, :]).ravel()
            G = sp.csr_matrix((np.tile(row.coef[V], N - 1), (rows, cols)), shape=(N - 1, nvar))
            if np.isfinite(row.upper):
                yield G, np.full(N - 1, row.upper)
            if np.isfinite(row.lower):
                yield -G, np.full(N - 1, -row.lower)
        slew = slew_rows(self.lp)
        if slew is not None:  # |w_{k+1} - w_k| <= slew / s
            j = np.arange(N - 1)
            G = sp.csr_matrix((np.r_[np.full(N - 1, slew.scale), np.full(N - 1, -slew.scale)],
                               (np.r_[j, j], np.r_[nz + j + 1, nz + j])), shape=(N - 1, nvar))
            yield G, np.ones(N - 1)
            yield -G, np.ones(N - 1)

    # ------------------------------------------------------------------
    def outcome(self, x, tf, N, exact, status="", iterations=0, backend=""):
        """The ``ctrlfric._lp.outcome.SolveOutcome`` of the banded LP's variables
        ``x`` at ``tf`` (see :meth:`sampled_outcome`)."""
        nv = self.lp.tracked.size
        nz = nv * N
        u = x[nz:nz + N]
        z = np.empty((self.lp.plant.nstates, N + 1))
        z[:, 0] = self.lp.x0 / self.lp.state_scale
        z[self.lp.tracked, 1:] = x[:nz].reshape(N, nv).T
        if self.lp.condensed.size:
            As, Bs, bias = self.lp.scaled_model(tf, N)
            z[self.lp.condensed] = propagate(As, Bs, bias, z[:, 0], u)[self.lp.condensed]
        return self.lp.sampled_outcome(tf, N, exact, u, z, x[nz + N], x[nz + N + 1], status,
                                    iterations, backend)

    def row_change(self, program, x, tf, N):
        """``step -> `` the change of the rows ``A x - b`` of ``program`` (equalities, then
        inequalities) when ``t_f`` moves by ``step`` with ``x`` fixed."""
        def change(step):
            moved = self.build(tf + step, N, final_rows=program.final_rows,
                               free_rows=program.free_rows)
            return np.concatenate([
                (moved.A_eq @ x - moved.b_eq) - (program.A_eq @ x - program.b_eq),
                (moved.A_ub @ x - moved.b_ub) - (program.A_ub @ x - program.b_ub)])
        return change

    def value_derivative(self, program, out, tf, N):
        """``dphi/dt_f`` of the reach LP from its marginals
        (``ctrlfric._lp.rows.reach_derivative``)."""
        duals = np.concatenate([out.marginals_eq, out.marginals_ub])
        return reach_derivative(duals, self.row_change(program, out.x, tf, N), tf)


def _from_triplets(parts, nrows, ncols):
    """CSR matrix of the COO parts ``(rows, cols, values)`` (one conversion, no stacking)."""
    rows, cols, vals = (np.concatenate([np.asarray(p[i]) for p in parts]) for i in range(3))
    return sp.csr_matrix((vals, (rows, cols)), shape=(nrows, ncols))
