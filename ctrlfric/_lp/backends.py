"""Backends that solve a linear program in one standard form.

The form is::

    minimize    c @ x
    subject to  A_eq @ x == b_eq,   A_ub @ x <= b_ub,   lb <= x <= ub

with sparse matrices.  Two backends are provided:

``"clarabel"``
    The interior-point solver Clarabel, called directly (it is installed with
    cvxpy).  Fast on the banded problems of :mod:`ctrlfric._lp.sampled`; its solutions
    are accurate to the absolute tolerance ``tol`` on the scaled rows.
``"highs"``
    HiGHS through :func:`scipy.optimize.linprog` (dual simplex).  Slower, but
    its solutions are vertices, which gives exactly bang-bang inputs; useful
    as an independent check of the first.
"""

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from ..exceptions import SolverError

__all__ = ["LinearProgram", "LPOutcome", "SolverCache", "solve_lp", "SOLVERS"]

#: names a design accepts: 'auto' is the condensed LP by HiGHS where few rows are in play
#: (:mod:`ctrlfric._lp.condensed`), else the banded LP by Clarabel; :func:`solve_lp` takes
#: the banded backends
SOLVERS = ("auto", "clarabel", "highs")


@dataclass
class LinearProgram:
    """A linear program in the standard form of this module."""

    c: np.ndarray
    A_eq: sp.spmatrix
    b_eq: np.ndarray
    A_ub: sp.spmatrix
    b_ub: np.ndarray
    lb: np.ndarray
    ub: np.ndarray
    #: positions of the final conditions kept by the builder (None: all)
    final_rows: np.ndarray | None = None


@dataclass
class LPOutcome:
    """What a backend reports: ``status`` is 'optimal', 'infeasible' or 'failed'.

    ``marginals_eq`` and ``marginals_ub`` (optimal outcomes only) are the
    sensitivities of the optimal objective to ``b_eq`` and ``b_ub``.
    """

    status: str
    x: np.ndarray | None
    objective: float
    message: str
    iterations: int
    marginals_eq: np.ndarray | None = None
    marginals_ub: np.ndarray | None = None


class SolverCache:
    """Clarabel solvers kept between LPs of the same sparsity pattern.

    The LPs of a minimum-time search at one sample count differ only in their
    numbers; a kept solver takes the new ``c``, ``A`` and ``b`` in place
    (``DefaultSolver.update``) and skips the setup (KKT ordering and symbolic
    factorisation, a quarter to a third of a solve at ``N`` in the
    thousands).  Results are those of a fresh solver with the first LP's
    equilibration.
    """

    def __init__(self):
        self._entries = {}

    def solver(self, key, pattern, make, c, A, b):
        """A solver for ``key`` holding ``(c, A, b)``: updated if kept, else ``make()``."""
        entry = self._entries.get(key)
        if entry is not None and _same_pattern(entry[1], pattern):
            entry[0].update(q=c, A=A.data, b=b)
            return entry[0]
        solver = make()
        self._entries[key] = (solver, pattern)
        return solver


def _same_pattern(p, q):
    return all(a.shape == b.shape and np.array_equal(a, b) for a, b in zip(p, q, strict=True))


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


def _solve_clarabel(lp, tol, polish=True, cache=None):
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


#: smallest feasibility tolerance HiGHS accepts
HIGHS_MIN_TOL = 1e-10


def _solve_highs(lp, tol, polish=True, time_limit=None):
    from scipy.optimize import linprog

    tol = max(tol, HIGHS_MIN_TOL)  # a vertex solution is exact to rounding anyway
    res = linprog(lp.c, A_ub=lp.A_ub if lp.A_ub.shape[0] else None,
                  b_ub=lp.b_ub if lp.A_ub.shape[0] else None,
                  A_eq=lp.A_eq, b_eq=lp.b_eq, bounds=np.column_stack([lp.lb, lp.ub]),
                  method="highs-ds",
                  options={"primal_feasibility_tolerance": tol,
                           "dual_feasibility_tolerance": tol,
                           **({} if time_limit is None else {"time_limit": time_limit})})
    if res.status == 0:
        m_ub = res.ineqlin.marginals if lp.A_ub.shape[0] else np.zeros(0)
        return LPOutcome("optimal", res.x, float(res.fun), res.message, int(res.nit),
                         marginals_eq=res.eqlin.marginals, marginals_ub=m_ub)
    if res.status == 2:
        return LPOutcome("infeasible", None, np.inf, res.message, int(res.nit))
    return LPOutcome("failed", None, np.nan, res.message, int(res.nit))


def solve_lp(lp, solver="clarabel", tol=1e-9, polish=True, cache=None, time_limit=None):
    """Solve ``lp`` with the named backend.

    Parameters
    ----------
    lp : LinearProgram
    solver : {'clarabel', 'highs'}
    tol : float
        Absolute feasibility and optimality tolerance on the (scaled) rows
        (HiGHS: at least 1e-10, its smallest).
    polish : bool
        Clarabel: refine the linear-system solves iteratively (about twice
        the time; row errors drop from about 1e-9 to 1e-10 or below).  HiGHS
        ignores it.
    cache : SolverCache, optional
        Clarabel: reuse the solver of an earlier LP with the same sparsity
        pattern.  HiGHS ignores it.
    time_limit : float, optional
        HiGHS: stop after this many seconds (the outcome is ``'failed'``).
        Clarabel is bounded by its 100 iterations instead.

    Returns
    -------
    LPOutcome

    Raises
    ------
    SolverError
        Unknown solver name.
    """
    if solver not in SOLVERS[1:]:
        raise SolverError(f"unknown LP solver {solver!r}; choose one of {SOLVERS[1:]}")
    try:
        if solver == "clarabel":
            return _solve_clarabel(lp, tol, polish, cache)
        return _solve_highs(lp, tol, polish, time_limit)
    except (ValueError, RuntimeError, ArithmeticError, np.linalg.LinAlgError) as err:
        # a solver's own exception (bad data, internal failure) becomes the package's
        return LPOutcome("failed", None, np.nan, f"{type(err).__name__}: {err}", 0)
