"""Banded Clarabel: the interior-point solver on the banded form of the sampled LP.

Clarabel (installed with cvxpy) is called directly.  Fast on the banded
problems of ``ctrlfric._lp.sampled.RestToRestLP.build`` (its work grows
linearly with ``N``); its solutions are accurate to the absolute tolerance
``tol`` on the scaled rows (1e-10 for the search's LPs, 1e-12 for the exact
LP, with iterative refinement).  Solvers are kept between LPs of one sparsity
pattern (``ctrlfric._lp.backends.standard_form.SolverCache``).
"""

import numpy as np
import scipy.sparse as sp

from .banded import solve_banded
from .standard_form import LPOutcome

__all__ = ["NAME", "solve", "solve_standard"]

NAME = "clarabel"

#: seconds of Clarabel's setup and first iteration (which its time limit cannot stop) per
#: second of building the banded LP: 3-4.4 for the setup alone on chains of 10-50 masses
#: at N = 400-1600 (0.07-1.35 s), the first iteration about as long again.  A solve begun
#: 9 s before a 60 s limit on a 50-mass chain at N = 1600 ended 28 s past it
SETUP_PER_BUILD = 8.0


def _stack_rows(blocks, n):
    """CSC matrix of row blocks: sparse matrices, or ``(columns, sign)`` for rows of the
    identity (the bounds), assembled in one conversion."""
    rows, cols, vals, offset = [], [], [], 0
    for block in blocks:
        if isinstance(block, tuple):
            idx, sign = block
            rows.append(offset + np.arange(idx.size))
            cols.append(idx)
            vals.append(np.full(idx.size, sign))
            offset += idx.size
        else:
            coo = block.tocoo()
            rows.append(offset + coo.row)
            cols.append(coo.col)
            vals.append(coo.data)
            offset += block.shape[0]
    return sp.csc_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                         shape=(offset, n))


def solve_standard(lp, tol, polish=True, cache=None, time_limit=None):
    """Clarabel on a ``ctrlfric._lp.backends.standard_form.LinearProgram``; it stops
    after 100 iterations or ``time_limit`` seconds (its ``MaxTime``: a failed
    outcome, no evidence either way)."""
    import clarabel

    n = lp.c.size
    finite_ub = np.flatnonzero(np.isfinite(lp.ub))
    finite_lb = np.flatnonzero(np.isfinite(lp.lb))
    fixed = np.intersect1d(finite_ub, finite_lb)
    fixed = fixed[lp.ub[fixed] == lp.lb[fixed]]
    ub_only = np.setdiff1d(finite_ub, fixed)
    lb_only = np.setdiff1d(finite_lb, fixed)
    A = _stack_rows([lp.A_eq, (fixed, 1.0), lp.A_ub, (ub_only, 1.0), (lb_only, -1.0)], n)
    b = np.concatenate([lp.b_eq, lp.ub[fixed], lp.b_ub, lp.ub[ub_only], -lp.lb[lb_only]])
    c = np.asarray(lp.c, float)
    nzero = lp.A_eq.shape[0] + fixed.size
    cones = [clarabel.ZeroConeT(nzero), clarabel.NonnegativeConeT(A.shape[0] - nzero)]
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    settings.tol_feas = tol
    settings.tol_gap_abs = tol
    settings.tol_gap_rel = tol
    settings.max_iter = 100
    # in-place data updates need the problem as given (our LPs have nothing to presolve)
    settings.presolve_enable = False
    settings.input_sparse_dropzeros = False
    # iterative refinement of the KKT solves costs about half the time; the search
    # LPs do without it, the final LP keeps it for the last digits of accuracy
    settings.iterative_refinement_enable = bool(polish)

    def make():
        return clarabel.DefaultSolver(sp.csc_matrix((n, n)), c, A, b, cones, settings)

    if cache is None:
        solver = make()
    else:
        pattern = (A.indptr, A.indices, np.array([nzero]))
        solver = cache.solver((bool(polish), tol, A.shape), pattern, make, c, A, b)
    # a kept solver holds the settings it was made with: the limit of this call is set
    settings.time_limit = np.inf if time_limit is None else max(float(time_limit), 0.0)
    solver.update(settings=settings)
    sol = solver.solve()
    status = str(sol.status)
    if status in ("Solved", "AlmostSolved"):
        # Clarabel's form is A x + s = b with dual z: d(objective)/db = -z
        z = np.asarray(sol.z)
        return LPOutcome("optimal", np.asarray(sol.x), float(sol.obj_val), status,
                         sol.iterations, marginals_eq=-z[:lp.A_eq.shape[0]],
                         marginals_ub=-z[nzero:nzero + lp.A_ub.shape[0]])
    if "Infeasible" in status:
        return LPOutcome("infeasible", None, np.inf, status, sol.iterations)
    return LPOutcome("failed", None, np.nan, status, sol.iterations)


def solve(lp, tf, N, *, exact=False, derivative=False, time_limit=None):
    """The banded LP of ``lp`` at ``tf`` by Clarabel (see
    ``ctrlfric._lp.backends.banded.solve_banded``)."""
    return solve_banded(lp, tf, N, exact=exact, derivative=derivative, time_limit=time_limit,
                        name=NAME, standard=solve_standard, setup_per_build=SETUP_PER_BUILD)
