"""The standard form of a linear program that the banded backends solve.

The form is::

    minimize    c @ x
    subject to  A_eq @ x == b_eq,   A_ub @ x <= b_ub,   lb <= x <= ub

with sparse matrices: :class:`LinearProgram`, what a backend reports of it
(:class:`LPOutcome`), and the Clarabel solvers kept between LPs of one
sparsity pattern (:class:`SolverCache`).
"""

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

__all__ = ["LinearProgram", "LPOutcome", "SolverCache", "run_standard"]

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
    #: which of those conditions are left free, without tolerance rows (None: none)
    free_rows: np.ndarray | None = None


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


def run_standard(solve, lp, tol, polish=True, cache=None, time_limit=None):
    """``solve(lp, tol, polish, cache, time_limit)``, a solver's own exception (bad data,
    internal failure) reported as a failed :class:`LPOutcome`."""
    try:
        return solve(lp, tol, polish=polish, cache=cache, time_limit=time_limit)
    except (ValueError, RuntimeError, ArithmeticError, np.linalg.LinAlgError) as err:
        return LPOutcome("failed", None, np.nan, f"{type(err).__name__}: {err}", 0)
