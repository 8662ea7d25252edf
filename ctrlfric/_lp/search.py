"""Search of the minimum final time for a fixed sample count.

The reach value ``phi(t_f)`` of ``ctrlfric._lp.sampled.RestToRestLP`` rises
through 1 at the minimum final time, and every reach LP also returns its
derivative ``dphi/dt_f`` (from the LP's marginals, no extra solve).  The
search runs safeguarded Newton steps on

    g(t_f) = sign(phi) sqrt|phi| - 1,      dg/dt_f = (dphi/dt_f) / (2 sqrt(phi)),

which is nearly linear in ``t_f`` (a rigid body covers a ``t_f^2`` fraction
of a move), on a ladder of sample counts:

1. a coarse grid (``coarse_samples``, cheap LPs) from the rigid-body
   estimate, to a relative step of 1e-3;
2. for large ``N`` an intermediate grid of about ``sqrt(coarse_samples N)``
   samples, to a relative step of 1e-5;
3. the requested ``N``: Newton estimates of the root, each aimed below it,
   until a reach LP ``lo`` with ``phi < 1`` (so the exact LP is infeasible
   there) lies so close that ``hi = lo + 0.95 rtol t_f`` is predicted to have
   ``phi >= 1 + 3e-8``.  The exact LP is then solved at ``hi`` (at most
   ``0.3 rtol t_f`` or that margin above the estimate): its solution is the
   design, and ``hi - lo <= 0.95 rtol hi``.  The reach LPs aim at the middle
   of that window of ``lo`` points.

Steps stay inside the bracket once there is one (regula falsi when Newton
leaves it, bisection when it stalls) and at most halve or double ``t_f``
otherwise.  The reported ``t_f`` exceeds the sampled minimum by at most
``rtol * t_f``.  Should the exact LP reject ``hi`` (numerically marginal),
it is tried again up to three times, each ``rtol t_f`` higher; ``lower``
then shows the wider bracket.  Where the reach values mislead (they point
below a time already shown infeasible, never settle, or the solver fails just
above a certified point), exact LPs alone close the bracket: steps grow
geometrically above the last miss (a secant on the slack where two misses
measured one) to a feasible time, then bisection.

:class:`Search` holds the run: the design's ``ctrlfric._lp.policy.SolvePolicy``
(backends, fallbacks, one ``ctrlfric._lp.budget.Budget`` of LPs and
seconds), the LP history and the hook through which cut rows enter the LP
during the search.  Every LP answers with a typed
``ctrlfric._lp.outcome.SolveOutcome``; running out of budget is an
exception of its own type that passes straight through.
"""

from dataclasses import dataclass, field

import numpy as np

from ..exceptions import InfeasibleError
from ..model.intersample import spans_half_period
from .budget import Budget
from .outcome import FAILED, INFEASIBLE, SolveOutcome
from .policy import SolvePolicy

__all__ = ["MinimumTimeSearch", "Search", "minimum_time", "sample_ladder"]

#: the exact LP is solved where the reach value is predicted at least this far above 1 ...
EXACT_MARGIN = 3e-8
#: ... and at least this many ``rtol t_f`` above the root estimate
HI_OFFSET = 0.3
#: exact-LP attempts moved up by ``rtol t_f`` when the solver rejects one
MAX_EXACT_RETRIES = 3
#: relative Newton step at which the coarse and intermediate grids stop
LEVEL_STEP_TOL = (1e-3, 1e-5)
#: steps back towards the last usable point when a reach LP cannot hold the velocity
MAX_RETREATS = 6
#: smallest N that uses an intermediate grid
INTERMEDIATE_FROM = 1000
#: doublings of t_f on an estimating grid whose first reach LPs fail
MAX_FAILED_DOUBLINGS = 3
#: growth of the step above the last miss while no exact LP has succeeded
EXACT_GROWTH = 4.0


@dataclass
class MinimumTimeSearch:
    """Record of a minimum-time search.

    Attributes
    ----------
    tf : float
        Final time of the design (the bracket's upper end, where the exact
        LP was solved).
    lower : float
        Largest final time found infeasible (a reach LP with ``phi < 1``).
    solution : SampledSolution
        Exact LP solution at ``tf``.
    lp_solves : int
        Number of LPs solved, on every grid.
    history : list of (N, tf, phi)
    """

    tf: float
    lower: float
    solution: object
    lp_solves: int
    history: list = field(default_factory=list)


@dataclass
class _Point:
    """``g`` and ``dg/dt_f`` of a reach solution (see the module notes)."""

    tf: float
    g: float
    slope: float | None
    solution: object

    @classmethod
    def of(cls, tf, solution):
        root = np.sqrt(abs(solution.phi))
        slope = None
        if solution.dphi_dtf is not None and solution.phi > 0:
            slope = solution.dphi_dtf / (2 * root)
        return cls(tf, float(np.sign(solution.phi) * root - 1.0), slope, solution)


class _Bracket:
    """Tightest computed points on either side of the root."""

    def __init__(self):
        self.lo = self.hi = None

    def add(self, p):
        if p.g >= 0:
            if self.hi is None or p.tf < self.hi.tf:
                self.hi = p
        elif self.lo is None or p.tf > self.lo.tf:
            self.lo = p

    @property
    def closed(self):
        return self.lo is not None and self.hi is not None

    def width(self):
        return (self.hi.tf - self.lo.tf) / self.hi.tf


def _newton_estimate(p, bracket, previous):
    """Root estimate from ``p``: Newton, else a secant, else a t_f^2 growth step.

    Where ``phi <= 0`` (the elastic slack is large: no input comes near the target) and
    its derivative is positive, Newton on ``phi`` itself (``g`` has no slope there); where
    ``phi`` is convex in ``t_f`` that step lands above the root, and the bracket closes
    from there.  Without a slope the time doubles (after cut rows entered at the minimum of a
    50-mass chain, ``phi`` fell below 0 there and doubling cost ten LPs to come back).
    """
    slope = p.slope
    if (slope is None or slope <= 0) and previous is not None and previous.tf != p.tf:
        slope = (p.g - previous.g) / (p.tf - previous.tf)
    phi, dphi = p.solution.phi, p.solution.dphi_dtf
    if slope is not None and slope > 0 and phi > 0:
        est = p.tf - p.g / slope
    elif phi <= 0 and dphi is not None and dphi > 0:
        est = p.tf + (1.0 - phi) / dphi
    else:  # phi ~ t_f^2 (a rigid body): step to where that model gives phi = 1
        est = p.tf / np.sqrt(phi) if phi > 0 else 2.0 * p.tf
    est = float(np.clip(est, 0.5 * p.tf, 2.0 * p.tf))
    if bracket.closed and not bracket.lo.tf < est < bracket.hi.tf:
        lo, hi = bracket.lo, bracket.hi
        est = lo.tf - lo.g * (hi.tf - lo.tf) / (hi.g - lo.g)  # regula falsi
    return est


def _inside(est, bracket, guard):
    """Keep ``est`` at least ``guard`` inside a closed bracket."""
    if not bracket.closed:
        return est
    lo, hi = bracket.lo.tf, bracket.hi.tf
    if hi - lo <= 2 * guard:
        return 0.5 * (lo + hi)
    return float(min(max(est, lo + guard), hi - guard))


def sample_ladder(num_samples, coarse_samples):
    """Grids of the search: coarse, intermediate (large N) and the requested N.

    Examples
    --------
    >>> sample_ladder(400, 48), sample_ladder(3200, 48), sample_ladder(60, 48)
    ([48, 400], [48, 392, 3200], [60])
    """
    ladder = [num_samples]
    if num_samples > 1.5 * coarse_samples:
        ladder.insert(0, coarse_samples)
        if num_samples >= INTERMEDIATE_FROM:
            ladder.insert(1, int(round(np.sqrt(coarse_samples * num_samples))))
    return ladder


def _exact_secant(slacks, rtol):
    """Root of the slack from the two latest misses (a convex decreasing slack: the secant
    undershoots, so aim a little above it), or None."""
    if len(slacks) < 2:
        return None
    (t1, s1), (t2, s2) = sorted(slacks)[-2:]
    if not (s1 > s2 > 0 and t2 > t1):
        return None
    return max((t2 + s2 * (t2 - t1) / (s1 - s2)) * (1 + 0.5 * rtol), t2 * (1 + rtol))


class Search:
    """The minimum-time search of one LP under one policy and budget.

    Parameters
    ----------
    policy : SolvePolicy
        Backends, fallbacks and the budget every LP spends.
    rtol : float
        Relative width of the final bracket.
    tf_max : float
        The search gives up above this final time.
    coarse_samples : int, optional
        ``N`` of the coarse pre-search.
    on_solution : callable, optional
        ``on_solution(solution, N) -> bool`` is called with every reach LP's
        solution; True means it added rows to the LP (cuts only remove
        inputs), and the reach LP is solved again at the same ``t_f``.  Lower
        points of the bracket stay valid; upper ones are found again.
    """

    def __init__(self, policy, *, rtol, tf_max, coarse_samples=48, on_solution=None):
        self.policy, self.budget = policy, policy.budget
        self.rtol, self.tf_max, self.coarse_samples = rtol, tf_max, coarse_samples
        self.on_solution = on_solution
        #: (N, tf, phi) of every LP of the current run (phi None: no solution)
        self.history = []
        #: additions of rows through ``on_solution`` in the current run
        self.generation = 0

    # ---- one LP ---------------------------------------------------------------
    def _reach(self, tf, N, estimate=False):
        """``(point, outcome)`` of the reach LP at ``tf`` (point None unless solved), with
        the rows ``on_solution`` adds solved in at once (``estimate``: a grid that only
        estimates the root, :meth:`SolvePolicy.reach`)."""
        out = self.policy.reach(tf, N, estimate=estimate)
        # a slack penalty too weak for the solution (RestToRestLP.stiffen_penalty) is
        # raised, and cut rows found on it (the velocity between samples, say) enter the
        # LP at once: the search goes on with them instead of certifying a minimum first
        while out.solved and (self.policy.lp.stiffen_penalty(out.solution) or (
                self.on_solution is not None and self.on_solution(out.solution, N))):
            self.generation += 1
            out = self.policy.reach(tf, N, estimate=estimate)
        if not out.solved:
            return None, out
        self.history.append((N, tf, out.solution.phi))
        return _Point.of(tf, out.solution), out

    def _exact(self, tf, N):
        """The exact LP's outcome at ``tf`` (recorded in the history)."""
        out = self.policy.exact(tf, N)
        self.history.append((N, tf, out.solution.phi if out.solved else None))
        return out

    def _may_double(self, bracket, failures):
        """Before the first point, a reach LP the condensed form cannot solve (or one
        that cannot keep the velocity positive) is tried again at twice the time, at most
        ``MAX_FAILED_DOUBLINGS`` times, instead of banded or refused: far below the
        minimum time the reach LP of a high-order plant is nearly degenerate (a 30-mass
        chain at 0.43 of its minimum time: HiGHS's solve error), and a random chain's
        first reach LP at the rigid-body time was infeasible where a later one is not."""
        return (bracket.lo is bracket.hi is None and failures < MAX_FAILED_DOUBLINGS
                and not self.budget.exhausted())

    def _resolved(self, tf, N):
        """The sample interval at ``tf`` is at most half the fastest mode's period."""
        return not spans_half_period(tf / N, self.policy.lp.intersample.period)

    def _give_up(self, outcome):
        """A grid whose LP gave no point says nothing of the finer ones, unless the budget
        is spent: then its answer is the search's (raised)."""
        if self.budget.exhausted():
            outcome.result()
        return None

    # ---- the run --------------------------------------------------------------
    def minimum(self, num_samples, guess, *, coarse=True, lower=None):
        """Smallest final time at which the sampled LP reaches the final state.

        Parameters
        ----------
        num_samples : int
            ``N`` of the design.
        guess : float
            Initial estimate of ``t_f`` (for instance the rigid-body time).
        coarse : bool, optional
            Run the coarse (and intermediate) grids first; False starts at
            ``num_samples`` from ``guess`` (a search again after cuts were
            added, from the previous minimum).
        lower : float, optional
            A final time already known to be infeasible (the previous search's
            lower bound when cut rows were added since: cuts only remove
            inputs).  When the reach LPs point below it, exact LPs close the
            bracket from there.

        Returns
        -------
        MinimumTimeSearch

        Raises
        ------
        InfeasibleError
            No final time up to ``tf_max`` reaches the target, or the budget
            of LPs ran out.
        SolverError
            The solvers failed before any point was certified, or the time ran
            out.
        """
        self.history, self.generation = [], 0
        used = self.budget.used
        *levels, final = (sample_ladder(num_samples, self.coarse_samples) if coarse
                          else [num_samples])
        start = guess
        for N, step_tol in zip(levels, LEVEL_STEP_TOL[:len(levels)], strict=True):
            # a grid too coarse for the plant (its sample interval spans a fast mode, so
            # the sampled velocity constraints conflict) says nothing about the fine grid
            estimate = self._estimate_root(N, start, step_tol)
            start = start if estimate is None else estimate
        lower, tf, solution = self._certified_root(final, start, floor=lower)
        return MinimumTimeSearch(tf=tf, lower=lower, solution=solution,
                                 lp_solves=self.budget.used - used, history=self.history)

    def _estimate_root(self, N, start, step_tol):
        """Newton on the grid ``N`` from ``start`` until the step is below ``step_tol``:
        the root estimate (not certified: the next grid refines it), or None where this
        grid gives none."""
        bracket, previous, x = _Bracket(), None, start
        failures = 0
        for _ in range(60):
            generation = self.generation
            p, out = self._reach(x, N, estimate=True)
            if p is None and out.status == FAILED and self._may_double(bracket, failures):
                failures += 1
                x *= 2.0
                continue
            if p is None:
                return self._give_up(out)
            if self.generation != generation:  # the penalty was raised: upper points stale
                bracket.hi, previous = None, None
            bracket.add(p)
            est = _inside(_newton_estimate(p, bracket, previous), bracket, 0.0)
            if abs(est - x) <= step_tol * x or (bracket.closed and bracket.width() <= step_tol):
                return est
            if est > self.tf_max:
                return self._give_up(SolveOutcome(INFEASIBLE, est, message=(
                    f"the target cannot be reached with t_f up to {self.tf_max:.4g} s "
                    f"(searched from {start:.4g} s, N = {N}); check the input bounds, "
                    "the friction and the final state")))
            previous, x = p, est
        return self._give_up(SolveOutcome(INFEASIBLE, x, message=(
            f"the minimum-time search did not settle on the {N}-sample grid near "
            f"{x:.6g} s")))

    def _certified_root(self, N, start, floor=None):
        """Bracket the root on the grid ``N``: ``lo`` a reach LP with ``phi < 1``, ``hi``
        an exact LP solution, ``hi - lo <= rtol hi``.  Returns ``(lo, hi, solution)``."""
        rtol = self.rtol
        bracket, previous, x = _Bracket(), None, start
        shrink, retreats, failures = [], 0, 0
        for _ in range(100):
            generation = self.generation
            # (a 50-mass chain's banded LP took a minute: no banded LP before a point)
            first = self._may_double(bracket, failures)
            p, out = self._reach(x, N, estimate=first)
            if p is None and out.status == FAILED and first and not self.budget.exhausted():
                failures += 1
                x *= 2.0
                continue
            if p is None and out.status == FAILED:
                if bracket.lo is None:
                    out.result()
                # numerical trouble just above a certified lower point: exact LPs take over
                return self._exact_bracket(N, bracket.lo.tf, [out])
            if p is None and previous is None and self._may_double(bracket, failures) and \
                    self._resolved(2.0 * x, N):
                # no point yet: the velocity cannot be kept positive this early (a body
                # that must be pushed back against a spring): try later, while the longer
                # sample interval still resolves the fastest mode (else the refusal and
                # its sampling hint are the answer)
                failures += 1
                x *= 2.0
                continue
            if p is None:
                # the velocity cannot be kept positive at this t_f (its sample interval is
                # too long for a fast mode): step back towards the last point that could
                if previous is None or retreats >= MAX_RETREATS or self.budget.exhausted():
                    out.result()
                retreats += 1
                x = 0.5 * (x + previous.tf)
                continue
            if self.generation != generation:  # rows were added: upper points may be stale
                bracket.hi, previous = None, None
                shrink.clear()
            bracket.add(p)
            est = _newton_estimate(p, bracket, previous)
            if floor is not None and est < floor:
                # the reach value points below a final time already shown infeasible (before
                # cuts were added, say): it misleads here, exact LPs take over from that floor
                return self._exact_bracket(N, floor, [SolveOutcome.known_infeasible(floor)])
            lo = bracket.lo
            # t_f above the root where phi exceeds 1 by EXACT_MARGIN (phi's slope from p)
            slope = p.solution.dphi_dtf
            margin = EXACT_MARGIN / slope if slope and slope > 0 else 0.5 * rtol * est
            widest = 0.95 * rtol * est  # hi - lo allowed
            if lo is not None and lo.tf + widest >= est + margin:
                # the root is pinned just above lo: the exact LP at hi gives the design
                hi = min(est + max(margin, HI_OFFSET * rtol * est), lo.tf + widest)
                misses = []
                for attempt in range(MAX_EXACT_RETRIES + 1):
                    exact = self._exact(hi * (1 + rtol) ** attempt, N)
                    if exact.solved:
                        return lo.tf, exact.solution.tf, exact.solution
                    misses.append(exact)
                # the reach value misled the search (its elastic penalty is too weak for
                # this plant's scaling): close the bracket with exact LPs alone
                return self._exact_bracket(N, lo.tf, misses)
            if bracket.closed:
                shrink.append(bracket.width())
            # aim into the window of lo points that let the exact LP follow
            est -= 0.5 * max(widest - margin, 0.1 * rtol * est)
            if len(shrink) >= 3 and shrink[-1] > 0.5 * shrink[-3]:  # Newton stalls: bisect
                est = 0.5 * (bracket.lo.tf + bracket.hi.tf)
                shrink.clear()
            est = _inside(est, bracket, 0.1 * rtol * x)
            if est > self.tf_max:
                raise InfeasibleError(f"the target cannot be reached with t_f up to "
                                      f"{self.tf_max:.4g} s (N = {N}, {self.budget.used} LPs); "
                                      "raise num_samples, or check the input bounds, the "
                                      "friction and the final state")
            if not bracket.closed and est < 1e-9 * self.tf_max:
                raise InfeasibleError("the manoeuvre appears feasible at any final time; "
                                      "check that initial_state and final_state differ")
            previous, x = p, est
        if bracket.lo is not None:  # the reach values never settled: exact LPs take over
            return self._exact_bracket(N, bracket.lo.tf,
                                       [SolveOutcome.known_infeasible(bracket.lo.tf)])
        raise InfeasibleError(f"could not bracket the minimum time near {x:.6g} s (N = {N})")

    def _exact_bracket(self, N, lower, misses):
        """Bracket the minimum time with exact LPs only (the fallback of the search).

        ``misses`` are the outcomes of exact LPs that did not solve; an
        infeasible one with a slack (or known from before) is evidence that the
        target is out of reach there, a failure is not.  Steps grow
        geometrically above the last miss (secant on the slack when two misses
        have one) until an exact LP succeeds, then bisection closes the bracket
        to ``rtol``.  Returns ``(lo, hi, solution)``.
        """
        rtol, tf_max = self.rtol, self.tf_max
        lo = lower
        slacks = []
        for miss in misses:
            if miss.evidence:
                lo = max(lo, miss.tf)
                if miss.slack is not None:
                    slacks.append((miss.tf, miss.slack))
        top = max(miss.tf for miss in misses)
        step = max(10 * rtol, 1e-6)
        hi = None
        last = misses[-1]
        while hi is None:
            est = top * (1 + min(step, 1.0))  # at most doubling, up to tf_max itself
            guess = _exact_secant(slacks, rtol)
            if guess is not None:
                est = min(est, guess)
            if top < tf_max < est:
                est = tf_max
            elif est > tf_max:
                raise InfeasibleError(
                    f"the target cannot be reached with t_f up to {tf_max:.4g} s (N = {N}): "
                    f"{self.budget.used} LPs tried, the exact LP missed at every t_f from "
                    f"{misses[0].tf:.6g} to {top:.6g} s (last: {last}); raise num_samples or "
                    "the input bounds")
            out = self._exact(est, N)
            if out.solved:
                hi = out.solution
                continue
            last, top = out, est
            if out.slack is not None:
                lo = max(lo, est)
                slacks.append((est, out.slack))
            step *= EXACT_GROWTH
        while (hi.tf - lo) > 0.95 * rtol * hi.tf:
            left = self.budget.solves_left
            if left is not None and left < 2:
                break  # out of LPs: the verified hi stands, MinimumTimeSearch.lower shows it
            mid = 0.5 * (lo + hi.tf)
            guess = _exact_secant(slacks, rtol)
            if guess is not None and lo < guess < hi.tf:
                mid = guess
            for _ in range(3):
                out = self._exact(mid, N)
                if out.solved or out.slack is not None:
                    break
                mid += 0.25 * (hi.tf - mid)  # a solver failure is no evidence: move up
            if out.solved:
                hi = out.solution
            elif out.slack is not None:
                lo = mid
                slacks.append((mid, out.slack))
            else:
                break  # the bracket stays wider than rtol; MinimumTimeSearch.lower shows it
        return lo, hi.tf, hi


def minimum_time(lp, num_samples, guess, *, rtol=1e-7, coarse_samples=48,
                 max_lp_solves=80, tf_max=None, coarse=True, lower=None, on_solution=None,
                 budget=None):
    """Smallest final time at which the sampled LP reaches the final state.

    A :class:`Search` of ``lp`` under its own ``ctrlfric._lp.policy.SolvePolicy``.

    Parameters
    ----------
    lp : RestToRestLP
    num_samples : int
        ``N`` of the design.
    guess : float
        Initial estimate of ``t_f`` (for instance the rigid-body time).
    rtol : float
        Relative width of the final bracket.
    coarse_samples : int
        ``N`` of the coarse pre-search (skipped when ``num_samples`` is not
        larger).
    max_lp_solves : int
        Budget of LP solves (when no ``budget`` is given).
    tf_max : float, optional
        The search gives up above this final time (default ``100 guess``).
    coarse, lower, on_solution
        As in :meth:`Search.minimum` and :class:`Search`.
    budget : Budget, optional
        A budget of LPs and seconds shared with other work (default: one of
        ``max_lp_solves`` LPs and no time limit).

    Returns
    -------
    MinimumTimeSearch

    Raises
    ------
    InfeasibleError
        No final time up to ``tf_max`` reaches the target, or the budget
        of LPs ran out.

    Examples
    --------
    >>> import ctrlfric as cf
    >>> from ctrlfric._lp.sampled import RestToRestLP
    >>> plant = cf.plant.frictional_plant(cf.mass_spring_chain([1, 1], 1.0))
    >>> lp = RestToRestLP(plant, [0, 0, 0, 0], [1, 1, 0, 0], -1, 1, time_scale=2.0,
    ...                   velocity_epsilon=1e-6, breakaway_margin=1e-6)
    >>> search = minimum_time(lp, 200, 2.0)
    >>> round(search.tf, 3), search.lower < search.tf
    (4.218, True)
    """
    budget = Budget(max_lp_solves, None) if budget is None else budget
    search = Search(SolvePolicy(lp, budget), rtol=rtol,
                    tf_max=100.0 * guess if tf_max is None else tf_max,
                    coarse_samples=coarse_samples, on_solution=on_solution)
    return search.minimum(num_samples, guess, coarse=coarse, lower=lower)
