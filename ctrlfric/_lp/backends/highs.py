"""Banded HiGHS: the dual simplex, through :func:`scipy.optimize.linprog`, on the banded form.

Slower than Clarabel on the banded LP, but its solutions are vertices, which
gives exactly bang-bang inputs: the policy's fallback where Clarabel fails,
the vertex re-solve of an interior-point design that misses its target by
more than ``RESOLVE_ABOVE`` (``ctrlfric._lp.policy``), and an independent
check of the others.
"""

import numpy as np
from scipy.optimize import linprog

from .banded import solve_banded
from .standard_form import LPOutcome

__all__ = ["NAME", "HIGHS_MIN_TOL", "solve", "solve_standard"]

NAME = "highs"

#: smallest feasibility tolerance HiGHS accepts
HIGHS_MIN_TOL = 1e-10


def solve_standard(lp, tol, polish=True, cache=None, time_limit=None, method="highs-ds",
                   max_iterations=None, presolve=True):
    """HiGHS's dual simplex on a ``ctrlfric._lp.backends.standard_form.LinearProgram``
    (``polish`` and ``cache`` are not used: a vertex is exact to rounding; ``method`` is
    :func:`scipy.optimize.linprog`'s, ``'highs-ipm'`` for the interior point;
    ``max_iterations`` caps its iterations, an outcome 'failed' where it is reached;
    ``presolve=False`` skips HiGHS's presolve)."""
    tol = max(tol, HIGHS_MIN_TOL)  # a vertex solution is exact to rounding anyway
    res = linprog(lp.c, A_ub=lp.A_ub if lp.A_ub.shape[0] else None,
                  b_ub=lp.b_ub if lp.A_ub.shape[0] else None,
                  A_eq=lp.A_eq, b_eq=lp.b_eq, bounds=np.column_stack([lp.lb, lp.ub]),
                  method=method,
                  options={"primal_feasibility_tolerance": tol,
                           "dual_feasibility_tolerance": tol,
                           **({} if time_limit is None else {"time_limit": time_limit}),
                           **({} if max_iterations is None else {"maxiter": max_iterations}),
                           **({} if presolve else {"presolve": False})})
    if res.status == 0:
        m_ub = res.ineqlin.marginals if lp.A_ub.shape[0] else np.zeros(0)
        return LPOutcome("optimal", res.x, float(res.fun), res.message, int(res.nit),
                         marginals_eq=res.eqlin.marginals, marginals_ub=m_ub)
    if res.status == 2:
        return LPOutcome("infeasible", None, np.inf, res.message, int(res.nit))
    return LPOutcome("failed", None, np.nan, res.message, int(res.nit))


def solve(lp, tf, N, *, exact=False, derivative=False, time_limit=None):
    """The banded LP of ``lp`` at ``tf`` by HiGHS (see
    ``ctrlfric._lp.backends.banded.solve_banded``)."""
    return solve_banded(lp, tf, N, exact=exact, derivative=derivative, time_limit=time_limit,
                        name=NAME, standard=solve_standard)
