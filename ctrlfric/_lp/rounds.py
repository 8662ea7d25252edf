"""The design's minimum-time search with its cut rounds and retries, under one budget.

:class:`CutSearch` is the one search object of a design
(:func:`ctrlfric.design_rest_to_rest`):

1. the minimum-time ``ctrlfric._lp.search.Search`` with cuts *during*
   the search: a reach solution within ``EARLY_CUT_BAND`` of 1 on the design's
   grid is checked between the samples (``ctrlfric._lp.cuts.find_cuts``,
   and ``ctrlfric._lp.cuts.find_bound_cuts`` unless its solve checked the
   bounds), and the rows it violates enter the LP at once;
2. cut rounds *after* it (:meth:`CutSearch.with_cuts`): the certified solution
   is checked once more; cuts found there are added and, since cuts only
   remove inputs, the exact LP is tried at the same ``t_f`` before a new
   search from the last lower bound (up to ``MAX_CUT_ROUNDS``);
3. the retry with the body kept sliding: a search that fails with breakaway
   rows in its LP runs once more with those rows turned into
   ``v_k >= eps + SLIDING_SPEED`` stuck tolerances
   (``ctrlfric._lp.sampled.RestToRestLP.keep_sliding``);
4. with the user's cvxpy callables, the search goes on through cvxpy from the
   LP's minimum time (``ctrlfric._lp.convex.convex_minimum_time``), with
   cut rounds of its own.

Every LP of all of these spends the one ``ctrlfric._lp.budget.Budget``
of the design (``design.max_lp_solves``, ``design.max_seconds``).
"""

import numpy as np

from ..exceptions import InfeasibleError, SolverError
from .convex import convex_minimum_time
from .cuts import find_bound_cuts, find_cuts
from .search import MinimumTimeSearch, Search

__all__ = ["CutSearch", "MAX_CUT_ROUNDS", "SLIDING_SPEED", "EARLY_CUT_BAND"]

#: rounds of cuts (intersample velocity, breakaway, state bounds) added and searched again
#: (a frictional 20-mass chain at N = 800 still crept backwards between samples after 8
#: and was designed again at 1600; with up to 20 it verifies, in 46 LPs instead of 51)
MAX_CUT_ROUNDS = 20
#: a search that fails with breakaway rows in its LP is tried again with the body kept
#: sliding at their samples, this many stuck tolerances above the velocity floor (the
#: stuck rule calls a body stuck up to one)
SLIDING_SPEED = 2.0
#: reach solutions whose value lies this close to 1 are checked for cuts during the search
EARLY_CUT_BAND = 1e-3


def bound_cuts_of(lp, solution):
    """State-bound cuts of a solution, unless its LP solve checked them already."""
    return [] if solution.bounds_checked else find_bound_cuts(lp, solution)


class CutSearch:
    """The minimum time of one design's LP, with cut rounds and retries.

    Parameters
    ----------
    policy : SolvePolicy
        The design's LP, backends and budget.
    num_samples : int
        ``N`` of the design.
    time_scale : float
        ``T`` of the manoeuvre: the first guess of ``t_f``.
    rtol : float
        Relative width of the certified bracket.
    stuck_tolerance : float
        Velocity above the floor below which the body counts as stuck.
    tf_max : float
        No ``t_f`` above this is tried.
    coarse_samples : int
        ``N`` of the coarse pre-search.
    guess : float, optional
        A final time near the minimum (the design on a coarser grid, when the
        design is made again on a finer one): the search starts there on the
        design's grid, without the coarse grids.  Default: from ``time_scale``,
        through the coarse grids.

    Attributes
    ----------
    rounds : int
        Cut rounds so far: during the search, after it, and within the
        condensed LP's solves.
    """

    def __init__(self, policy, *, num_samples, time_scale, rtol, stuck_tolerance, tf_max,
                 coarse_samples, guess=None):
        self.policy, self.lp, self.budget = policy, policy.lp, policy.budget
        self.N, self.T, self.rtol = num_samples, time_scale, rtol
        self.guess = guess
        self.stuck_tolerance, self.tf_max = stuck_tolerance, tf_max
        self.coarse_samples = coarse_samples
        self.early_rounds = 0
        self.rounds = 0
        kw = dict(rtol=rtol, tf_max=tf_max, coarse_samples=coarse_samples)
        self._first = Search(policy, on_solution=self._cut_early, **kw)
        self._again = Search(policy, **kw)
        self.lp.inline_bound_cuts = (num_samples, EARLY_CUT_BAND)

    def _cut_early(self, solution, n):
        """Cuts of a reach solution on the design's grid enter the LP during the search."""
        # only near the root: cuts of an input far from the minimum (its structure can
        # differ, with restarts the design will not have) would constrain the LP for nothing
        if n != self.N or self.early_rounds >= MAX_CUT_ROUNDS or \
                abs(solution.phi - 1.0) > EARLY_CUT_BAND:
            return False
        velocity, breakaway = find_cuts(self.lp, solution, self.stuck_tolerance)
        bounds = bound_cuts_of(self.lp, solution)
        if not (velocity or breakaway or bounds):
            return False
        self.early_rounds += 1
        self.lp.add_cuts(self.N, solution.tf / self.N, velocity, breakaway, bounds)
        return True

    def with_cuts(self, first, again):
        """Search (``first()``), then cut and search again (``again(search)``) until no cut
        is violated; the last :class:`~ctrlfric._lp.search.MinimumTimeSearch` and the
        rounds it took."""
        lp, N = self.lp, self.N
        search, rounds = first(), 0
        while rounds < MAX_CUT_ROUNDS:
            velocity, breakaway = find_cuts(lp, search.solution, self.stuck_tolerance)
            bounds = bound_cuts_of(lp, search.solution)
            if not (velocity or breakaway or bounds):
                break
            rounds += 1
            lp.add_cuts(N, search.tf / N, velocity, breakaway, bounds)
            if self.budget.exhausted():
                raise InfeasibleError(f"the minimum-time search used its budget of "
                                      f"{self.budget.max_solves} LPs while keeping the velocity "
                                      "positive between samples; raise max_lp_solves or "
                                      "num_samples")
            search = again(search)
        return search, rounds

    def _search_first(self):
        if self.guess is not None:
            return self._first.minimum(self.N, self.guess, coarse=False)
        return self._first.minimum(self.N, self.T)

    def _search_again(self, search):
        """After a cut round: the exact LP at the same ``t_f`` (cuts only remove inputs, so
        the lower end stays infeasible), else a new search from the last lower bound."""
        out = self.policy.exact(search.tf, self.N)
        if not out.solved:
            return self._again.minimum(self.N, search.tf, coarse=False, lower=search.lower)
        return MinimumTimeSearch(tf=search.tf, lower=search.lower, solution=out.solution,
                                 lp_solves=1, history=search.history + [(self.N, search.tf, 1.0)])

    def _lp_path(self):
        """The search with cuts; where it fails with breakaway rows in the LP, once more
        with the body kept sliding at those samples."""
        lp, N = self.lp, self.N
        try:
            return self.with_cuts(self._search_first, self._search_again)
        except InfeasibleError as err:
            cuts = lp.cuts.get(N)
            if cuts is None or not cuts.breakaway or self.budget.exhausted():
                raise
            moved = lp.keep_sliding(N, SLIDING_SPEED * self.stuck_tolerance)
            self.early_rounds = 0
            try:
                return self.with_cuts(self._search_first, self._search_again)
            except InfeasibleError as again:
                raise InfeasibleError(f"{err}; again with the body kept sliding at the "
                                      f"{moved} samples where it could not break loose from "
                                      f"stiction: {again}") from None

    def _without_restarts(self, search):
        """The search's lower end made a lower bound where restart rows shaped it.

        Breakaway and sliding rows (:meth:`RestToRestLP.take_restart_rows`) are
        added where a provisional solution stopped; they stay at every later
        ``t_f`` and remove inputs that never stop, so an infeasible LP with them
        bounds nothing (random 5-mass chains were certified 0.8-1.3 % above an
        always-sliding input).  Their relaxation is solved at ``lower``:

        * infeasible with evidence: ``lower`` is a lower bound after all;
        * feasible: the relaxation's minimum time is searched (velocity and
          bound cuts as usual); where its solution breaks loose wherever it
          restarts (no breakaway row violated) it is the design, faster;
          otherwise the design stays and its ``lower`` becomes the relaxation's
          lower end, so ``tf_certified`` says whether the bracket holds;
        * no answer before any lower end of the relaxation (a solver failure,
          the budget spent): ``lower`` is NaN (not certified).

        Returns ``(search, rounds)`` with the cut rounds of the relaxation.
        """
        lp, N = self.lp, self.N
        cuts = lp.cuts.get(N)
        if cuts is None or not (cuts.breakaway or cuts.sliding) or \
                not np.isfinite(search.lower):
            return search, 0
        saved = lp.take_restart_rows(N)
        adopted, rounds, bound = False, 0, np.nan
        try:
            out = self.policy.exact(search.lower, N)
            if not out.solved:
                bound = search.lower if out.evidence else np.nan
                return search, 0
            relaxed = self._again.minimum(N, search.lower, coarse=False)
            while True:
                bound = relaxed.lower  # cuts are rows of every input: a lower bound
                velocity, breakaway = find_cuts(lp, relaxed.solution, self.stuck_tolerance)
                if breakaway:  # it stops and restarts too weakly: not a design
                    return search, rounds
                bounds = bound_cuts_of(lp, relaxed.solution)
                if not (velocity or bounds):
                    adopted = True
                    relaxed.history = search.history + relaxed.history
                    return relaxed, rounds
                if rounds >= MAX_CUT_ROUNDS:
                    return search, rounds
                rounds += 1
                lp.add_cuts(N, relaxed.tf / N, velocity, (), bounds)
                relaxed = self._again.minimum(N, relaxed.tf, coarse=False,
                                              lower=relaxed.lower)
        except (InfeasibleError, SolverError):  # budget spent, solver trouble: the last bound
            return search, rounds
        finally:
            if not adopted:
                lp.restore_cuts(N, saved)
                search.lower = min(search.lower, bound) if np.isfinite(bound) else np.nan

    def run(self, manoeuvre=None, callables=()):
        """The design's search: the LP path, then the callables' through cvxpy.

        Parameters
        ----------
        manoeuvre : Manoeuvre, optional
            Needed with ``callables``.
        callables : sequence of callable, optional
            The user's cvxpy constraint callables.

        Returns
        -------
        MinimumTimeSearch
            Its ``lp_solves`` is the design's count so far.
        """
        search, rounds = self._lp_path()
        search, relaxed_rounds = self._without_restarts(search)
        self.rounds = rounds + relaxed_rounds + self.early_rounds + self.lp.inline_cut_rounds
        if callables:
            def convex(found):
                return convex_minimum_time(self.lp, self.N, manoeuvre, callables, found.lower,
                                           found.tf, rtol=self.rtol, tf_max=self.tf_max,
                                           budget=self.budget)

            found = search
            search, extra = self.with_cuts(lambda: convex(found), convex)
            self.rounds += extra
        search.lp_solves = self.budget.used
        return search
