"""The banded form of the sampled LP solved by a standard-form solver.

``ctrlfric._lp.sampled.RestToRestLP.build`` writes the LP with the states
as variables (the constraint matrix is banded and sparse); a backend of this
form is a solver of the standard form of
``ctrlfric._lp.backends.standard_form``.  The answer becomes a
``ctrlfric._lp.outcome.SolveOutcome``, with ``dphi/dt_f`` from the row
marginals where the reach form asks for it (envelope theorem,
``ctrlfric._lp.banded.BandedForm.value_derivative``).
"""

import time

from ..outcome import FAILED, INFEASIBLE, SolveOutcome
from .standard_form import run_standard

__all__ = ["solve_banded"]


def solve_banded(lp, tf, N, *, exact, derivative, time_limit, name, standard,
                 setup_per_build=None):
    """The banded LP of ``lp`` at ``tf`` by the standard-form solver ``standard``.

    Parameters
    ----------
    lp : RestToRestLP
    tf : float
    N : int
    exact, derivative : bool
        Exact form (``alpha = 1``, the smallest slack), or the reach form with
        ``dphi/dt_f`` when ``derivative``.
    time_limit : float or None
        Seconds the solver may take (HiGHS; Clarabel stops after its 100 iterations).
    name : str
        The backend's name (``SampledSolution.backend``).
    standard : callable
        ``standard(lp, tol, polish, cache, time_limit) -> LPOutcome``.
    setup_per_build : float, optional
        For a solver whose setup and first iteration its time limit cannot stop
        (Clarabel): their seconds per second of building the LP here (the build
        measures the machine and the LP's size at once).  The solver is not
        started where they would outlast the time left; the outcome is a failure
        that names the time limit.

    Returns
    -------
    SolveOutcome
    """
    started = time.perf_counter()
    program = lp.banded_form.build(tf, N, exact=exact)
    built = time.perf_counter() - started
    if time_limit is not None:
        time_limit = max(time_limit - built, 0.0)
        if setup_per_build is not None and time_limit < setup_per_build * built:
            return SolveOutcome(FAILED, float(tf), backend=name, message=(
                f"the LP solver {name!r} was not started at t_f = {tf:.6g} s, N = {N}: "
                f"its setup (about {setup_per_build * built:.2g} s for this LP) would "
                f"outlast the time limit ({time_limit:.2g} s left)"))
    out = run_standard(standard, program, lp.exact_tol if exact else lp.tol, polish=exact,
                       cache=lp.solver_cache, time_limit=time_limit)
    if out.status == "infeasible":
        return SolveOutcome(INFEASIBLE, float(tf), message=lp.infeasible_message(
            tf, N, exact, out.message), backend=name)
    if out.status != "optimal":
        advice = "try solver='highs' or" if name != "highs" else "try"
        return SolveOutcome(FAILED, float(tf), backend=name, message=(
            f"the LP solver {name!r} failed at t_f = {tf:.6g} s, N = {N}: {out.message}; "
            f"{advice} a different num_samples"))
    outcome = lp.banded_form.outcome(out.x, tf, N, exact, out.message, out.iterations, backend=name)
    if outcome.solved and derivative and not exact and out.marginals_eq is not None:
        outcome.solution.dphi_dtf = lp.banded_form.value_derivative(program, out, tf, N)
    return outcome
