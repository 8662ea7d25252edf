"""Search of the minimum final time for a fixed sample count.

The reach value ``phi(t_f)`` of :class:`ctrlfric._lp.sampled.RestToRestLP` rises
through 1 at the minimum final time, and every reach LP also returns its
derivative ``dphi/dt_f`` (from the LP's marginals, no extra solve).  The
search runs safeguarded Newton steps on

    g(t_f) = sign(phi) sqrt|phi| - sqrt(1 + margin),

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
then shows the wider bracket.
"""

import time
from dataclasses import dataclass, field

import numpy as np

from ..exceptions import InfeasibleError, SolverError

__all__ = ["MinimumTimeSearch", "minimum_time"]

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
    tf: float
    g: float
    slope: float | None
    solution: object


class _Counter:
    """Evaluate ``g`` and ``dg/dt_f`` by a reach LP, within a budget of solves."""

    def __init__(self, lp, budget, deadline=None, on_solution=None):
        self.lp, self.budget, self.count, self.history = lp, budget, 0, []
        self.deadline = deadline
        #: ``on_solution(solution, N) -> bool``: rows were added to the LP (cuts) and the
        #: reach LP is solved again at the same t_f; ``generation`` counts such additions
        self.on_solution = on_solution
        self.generation = 0

    def _spend(self):
        if self.count >= self.budget:
            raise InfeasibleError(f"the minimum-time search used its budget of "
                                  f"{self.budget} LPs without converging; raise "
                                  "max_lp_solves or loosen tf_rtol")
        if self.deadline is not None and time.perf_counter() > self.deadline:
            raise SolverError("the minimum-time search stopped at its time limit "
                              "(ctrlfric.config 'design.max_seconds'); "
                              "the LP solver is struggling with this plant: try "
                              "solver='highs' or a different num_samples")
        self.count += 1

    def _left(self):
        """Seconds left before the deadline (HiGHS's time limit), or None."""
        return None if self.deadline is None else max(1.0, self.deadline - time.perf_counter())

    def _reach(self, tf, N):
        self._spend()
        try:
            return self.lp.solve(tf, N, derivative=True, time_limit=self._left())
        except SolverError:  # the interior-point method stalled: dual simplex instead
            if self.lp.solver == "highs":
                raise
            self._spend()
            return self.lp.solve(tf, N, derivative=True, solver="highs",
                                 time_limit=self._left())

    def __call__(self, tf, N):
        sol = self._reach(tf, N)
        # cut rows found on this solution (the velocity between samples, say) enter the LP
        # at once: the search goes on with them instead of certifying a minimum first
        while self.on_solution is not None and self.on_solution(sol, N):
            self.generation += 1
            sol = self._reach(tf, N)
        self.history.append((N, tf, sol.phi))
        root = np.sqrt(abs(sol.phi))
        g = np.sign(sol.phi) * root - 1.0
        slope = None
        if sol.dphi_dtf is not None and sol.phi > 0:
            slope = sol.dphi_dtf / (2 * root)
        return _Point(tf, float(g), slope, sol)

    def exact(self, tf, N):
        """The exact LP's solution at ``tf``, or the error that rejected it.

        A numerical failure of the interior-point solver is retried once with
        HiGHS (dual simplex) before it counts as a miss.
        """
        self._spend()
        try:
            sol = self.lp.solve(tf, N, exact=True, time_limit=self._left())
        except SolverError as err:
            if self.lp.solver == "highs" or self.count >= self.budget:
                self.history.append((N, tf, None))
                return err
            self._spend()
            try:
                sol = self.lp.solve(tf, N, exact=True, solver="highs",
                                    time_limit=self._left())
            except (InfeasibleError, SolverError) as err2:
                self.history.append((N, tf, None))
                return err2
        except InfeasibleError as err:  # marginal so close to the minimum
            self.history.append((N, tf, None))
            return err
        self.history.append((N, tf, sol.phi))
        return sol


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
    """Root estimate from ``p``: Newton, else a secant, else a t_f^2 growth step."""
    slope = p.slope
    if (slope is None or slope <= 0) and previous is not None and previous.tf != p.tf:
        slope = (p.g - previous.g) / (p.tf - previous.tf)
    phi = p.solution.phi
    if slope is not None and slope > 0 and phi > 0:
        est = p.tf - p.g / slope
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


def _estimate_root(g, N, start, step_tol, tf_max):
    """Newton on the grid ``N`` from ``start`` until the step is below ``step_tol``.

    Returns the root estimate (not certified: the next grid refines it).
    """
    bracket, previous, x = _Bracket(), None, start
    for _ in range(60):
        p = g(x, N)
        bracket.add(p)
        est = _inside(_newton_estimate(p, bracket, previous), bracket, 0.0)
        if abs(est - x) <= step_tol * x or (bracket.closed and bracket.width() <= step_tol):
            return est
        if est > tf_max:
            raise InfeasibleError(
                f"the target cannot be reached with t_f up to {tf_max:.4g} s "
                f"(searched from {start:.4g} s, N = {N}); check the input bounds, "
                "the friction and the final state")
        previous, x = p, est
    raise InfeasibleError(f"the minimum-time search did not settle on the {N}-sample "
                          f"grid near {x:.6g} s")


def _certified_root(g, N, start, rtol, tf_max, floor=None):
    """Bracket the root on the grid ``N``: ``lo`` a reach LP with ``phi < 1``,
    ``hi`` an exact LP solution, ``hi - lo <= rtol hi``.

    Returns ``(lo, hi, exact_solution)``.
    """
    bracket, previous, x = _Bracket(), None, start
    shrink = []
    retreats = 0
    for _ in range(100):
        generation = g.generation
        try:
            p = g(x, N)
        except SolverError as err:
            if bracket.lo is None:
                raise
            # numerical trouble just above a certified lower point: exact LPs take over
            return _exact_bracket(g, N, bracket.lo.tf, [(x, err)], rtol, tf_max)
        except InfeasibleError:
            # the velocity cannot be kept positive at this t_f (its sample interval is too
            # long for a fast mode): step back towards the last point that could
            if previous is None or retreats >= MAX_RETREATS or g.count >= g.budget:
                raise
            retreats += 1
            x = 0.5 * (x + previous.tf)
            continue
        if g.generation != generation:  # rows were added: upper points may be stale
            bracket.hi, previous = None, None
            shrink.clear()
        bracket.add(p)
        est = _newton_estimate(p, bracket, previous)
        if floor is not None and est < floor:
            # the reach value points below a final time already shown infeasible (before
            # cuts were added, say): it misleads here, exact LPs take over from that floor
            return _exact_bracket(g, N, floor, [(floor, _Known())], rtol, tf_max)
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
                solution = g.exact(hi * (1 + rtol) ** attempt, N)
                if not isinstance(solution, Exception):
                    return lo.tf, solution.tf, solution
                misses.append((hi * (1 + rtol) ** attempt, solution))
            # the reach value misled the search (its elastic penalty is too weak for
            # this plant's scaling): close the bracket with exact LPs alone
            return _exact_bracket(g, N, lo.tf, misses, rtol, tf_max)
        if bracket.closed:
            shrink.append(bracket.width())
        # aim into the window of lo points that let the exact LP follow
        est -= 0.5 * max(widest - margin, 0.1 * rtol * est)
        if len(shrink) >= 3 and shrink[-1] > 0.5 * shrink[-3]:  # Newton stalls: bisect
            est = 0.5 * (bracket.lo.tf + bracket.hi.tf)
            shrink.clear()
        est = _inside(est, bracket, 0.1 * rtol * x)
        if est > tf_max:
            raise InfeasibleError(f"the target cannot be reached with t_f up to "
                                  f"{tf_max:.4g} s (N = {N}, {g.count} LPs); raise "
                                  "num_samples, or check the input bounds, the friction "
                                  "and the final state")
        if not bracket.closed and est < 1e-9 * tf_max:
            raise InfeasibleError("the manoeuvre appears feasible at any final time; "
                                  "check that initial_state and final_state differ")
        previous, x = p, est
    if bracket.lo is not None:  # the reach values never settled: exact LPs take over
        return _exact_bracket(g, N, bracket.lo.tf, [(bracket.lo.tf, _Known())], rtol, tf_max)
    raise InfeasibleError(f"could not bracket the minimum time near {x:.6g} s (N = {N})")


class _Known(InfeasibleError):
    """A final time known to be infeasible from an earlier search (no slack recorded)."""


def _slack(outcome):
    """The slack of an exact LP's miss (evidence of infeasibility), else None."""
    return getattr(outcome, "slack", None) if isinstance(outcome, InfeasibleError) else None


#: growth of the step above the last miss while no exact LP has succeeded
EXACT_GROWTH = 4.0


def _exact_bracket(g, N, lower, misses, rtol, tf_max):
    """Bracket the minimum time with exact LPs only (the fallback of the search).

    ``misses`` are ``(t_f, error)`` of exact LPs that failed; an
    :class:`InfeasibleError` with a slack is evidence that the target is out
    of reach there (a solver failure is not).  Steps grow geometrically above
    the last miss (secant on the slack when two misses have one) until an
    exact LP succeeds, then bisection closes the bracket to ``rtol``.
    Returns ``(lo, hi, exact_solution)``.
    """
    lo = lower
    slacks = []
    for t, err in misses:
        if isinstance(err, _Known):
            lo = max(lo, t)
        elif _slack(err) is not None:
            lo = max(lo, t)
            slacks.append((t, _slack(err)))
    top = max(t for t, _ in misses)
    step = max(10 * rtol, 1e-6)
    hi = None
    last = misses[-1][1]

    def secant():
        """Root of the slack from the two latest misses (a convex decreasing slack: the
        secant undershoots, so aim a little above it), or None."""
        if len(slacks) < 2:
            return None
        (t1, s1), (t2, s2) = sorted(slacks)[-2:]
        if not (s1 > s2 > 0 and t2 > t1):
            return None
        return max((t2 + s2 * (t2 - t1) / (s1 - s2)) * (1 + 0.5 * rtol), t2 * (1 + rtol))

    while hi is None:
        est = top * (1 + min(step, 1.0))  # at most doubling, up to tf_max itself
        guess = secant()
        if guess is not None:
            est = min(est, guess)
        if top < tf_max < est:
            est = tf_max
        elif est > tf_max:
            raise InfeasibleError(
                f"the target cannot be reached with t_f up to {tf_max:.4g} s (N = {N}): "
                f"{g.count} LPs tried, the exact LP missed at every t_f from {misses[0][0]:.6g} "
                f"to {top:.6g} s (last: {last}); raise num_samples or the input bounds")
        sol = g.exact(est, N)
        if isinstance(sol, Exception):
            last = sol
            top = est
            if _slack(sol) is not None:
                lo = max(lo, est)
                slacks.append((est, _slack(sol)))
            step *= EXACT_GROWTH
        else:
            hi = sol
    while (hi.tf - lo) > 0.95 * rtol * hi.tf:
        if g.count + 2 > g.budget:
            break  # out of LPs: the verified hi stands, MinimumTimeSearch.lower shows the gap
        mid = 0.5 * (lo + hi.tf)
        guess = secant()
        if guess is not None and lo < guess < hi.tf:
            mid = guess
        for _ in range(3):
            sol = g.exact(mid, N)
            if not isinstance(sol, Exception) or _slack(sol) is not None:
                break
            mid += 0.25 * (hi.tf - mid)  # a solver failure is no evidence: move up
        if isinstance(sol, Exception) and _slack(sol) is None:
            break  # the bracket stays wider than rtol; MinimumTimeSearch.lower shows it
        if isinstance(sol, Exception):
            lo = mid
            slacks.append((mid, _slack(sol)))
        else:
            hi = sol
    return lo, hi.tf, hi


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


def minimum_time(lp, num_samples, guess, *, rtol=1e-7, coarse_samples=48,
                 max_lp_solves=80, tf_max=None, coarse=True, deadline=None, lower=None,
                 on_solution=None):
    """Smallest final time at which the sampled LP reaches the final state.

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
        Budget of LP solves.
    tf_max : float, optional
        The search gives up above this final time (default ``100 guess``).
    lower : float, optional
        A final time already known to be infeasible (the previous search's
        lower bound when cut rows were added since: cuts only remove inputs).
        When the reach LPs point below it, exact LPs close the bracket from
        there.
    deadline : float, optional
        ``time.perf_counter()`` value after which no further LP is started
        (a :class:`SolverError` says so).
    coarse : bool
        Run the coarse (and intermediate) grids first; False starts at
        ``num_samples`` from ``guess`` (a search again after cuts were
        added, from the previous minimum).
    on_solution : callable, optional
        ``on_solution(solution, N) -> bool`` is called with every reach LP's
        solution; True means it added rows to the LP (cuts only remove
        inputs), and the reach LP is solved again at the same ``t_f``.  Lower
        points of the bracket stay valid; upper ones are found again.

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
    g = _Counter(lp, max_lp_solves, deadline, on_solution)
    tf_max = 100.0 * guess if tf_max is None else tf_max
    *levels, final = sample_ladder(num_samples, coarse_samples) if coarse else [num_samples]
    start = guess
    for N, step_tol in zip(levels, LEVEL_STEP_TOL[:len(levels)], strict=True):
        try:
            start = _estimate_root(g, N, start, step_tol, tf_max)
        except (InfeasibleError, SolverError) as err:
            if g.count >= g.budget or "time limit" in str(err):
                raise
            # a grid too coarse for the plant (its sample interval spans a fast mode, so
            # the sampled velocity constraints conflict) says nothing about the fine grid
            continue
    lower, tf, solution = _certified_root(g, final, start, rtol, tf_max, floor=lower)
    return MinimumTimeSearch(tf=tf, lower=lower, solution=solution, lp_solves=g.count,
                             history=g.history)
