"""Minimum time of a general plant: per schedule by LP, over schedules by MILP and local moves.

* :func:`schedule_minimum_time` brackets the smallest ``t_f`` at which the
  schedule LP (``ctrlfric._lp.schedule``) reaches the target and narrows
  the bracket to ``tf_rtol`` by steps that extrapolate the reach measure
  ``sigma`` (the smallest scaled final-state error) to zero, safeguarded by
  bisection.  The bracket is certified for that schedule: the LP at
  ``tf_lower`` cannot reach the target, the one at ``tf`` does.  With the
  schedule fixed per interval, the ``t_f`` that reach can be a window rather
  than a half-line (stretching ``t_f`` moves every change of mode), so the
  bracket is a lower edge of the window found from the first guess upwards,
  in small steps first; it is not a proof that no shorter window exists.
* :func:`milp_schedule` finds the minimum over every schedule of the sampled
  MILP (``ctrlfric._lp.sign_milp``) on ``N_milp`` intervals by bisection
  on ``t_f``, where its size and the time budget allow: the global minimum of
  that sampled problem to the bracket it returns.
* :func:`settled_schedule` is the schedule a solution asks for: stuck where
  its body creeps along the velocity floor (the paper's stuck samples, which
  the stick-slip model holds);
* :func:`reversed_schedule` reverses the body where such a solution rests in
  mid-move (where its sign rows hold it back);
* :func:`improve_schedule` moves each change of mode by whole intervals while
  ``t_f`` falls (a local search; each move is tried with one LP at the
  current ``t_f`` less ``MOVE_GAIN``).
"""

from dataclasses import dataclass

import numpy as np

from ..model.schedule import MotionSchedule
from .budget import OutOfTime
from .schedule import CREEP_FLOORS, FEASIBLE_SIGMA
from .sign_milp import SignMILP

__all__ = ["ScheduleDesign", "schedule_minimum_time", "milp_schedule", "improve_schedule",
           "settled_schedule", "reversed_schedule"]

#: the bracket of t_f grows (and shrinks) by this factor until it holds the minimum
GROWTH = 1.1
#: the first step of that growth (it doubles up to GROWTH)
FIRST_GROWTH = 0.02
#: a schedule whose rows cannot hold at this many t_f in a row is given up
MAX_BLOCKED = 10
#: a t_f beyond this many time scales is not searched
MAX_SCALES = 100.0
#: a move of a mode change is kept when it reaches the target this much sooner
MOVE_GAIN = 1e-6
#: times the MILP's upper t_f grows by GROWTH where it does not reach
MILP_GROWTHS = 3
#: relative width of the MILP's t_f bracket
MILP_RTOL = 1e-2


@dataclass
class ScheduleDesign:
    """The minimum time of one schedule: ``tf`` reaches, ``tf_lower`` does not."""

    schedule: object
    tf: float
    tf_lower: float
    solution: object
    lps: int

    @property
    def certified_rtol(self):
        """Relative width of the bracket."""
        return (self.tf - self.tf_lower) / self.tf


def _reach(lp, tf, N, schedule, budget):
    budget.spend()
    return lp.reach(tf, N, schedule, time_limit=budget.time_limit())


def schedule_minimum_time(lp, N, schedule, budget, tf_rtol, start, known=None, lower=None,
                          growth=None, retries=3):
    """The :class:`ScheduleDesign` of ``schedule`` on ``N`` intervals, or None when no
    ``t_f`` up to ``MAX_SCALES`` time scales reaches the target.

    Parameters
    ----------
    lp : ScheduleLP
    N : int
    schedule : MotionSchedule
    budget : Budget
    tf_rtol : float
    start : float
        First ``t_f`` tried.
    known : float, optional
        A ``t_f`` known to reach (the bracket's upper end).
    lower : float, optional
        A ``t_f`` below ``known`` known not to reach with this schedule (the lower end).
    growth : float, optional
        Largest factor between two ``t_f`` tried upwards (default ``GROWTH``; smaller
        steps find a narrow window of a prescribed schedule).
    retries : int, optional
        Searches above ``tf`` where the cut rows of the last solve put it out of reach.
    """
    T = lp.m.time_scale
    used = budget.used
    hi = known
    if hi is None:
        t, step, blocked = start, FIRST_GROWTH, 0
        while True:
            sigma, _ = _reach(lp, t, N, schedule, budget)
            if sigma <= FEASIBLE_SIGMA:
                hi = t
                break
            # rows that cannot hold at all (no breakaway where the schedule starts a run)
            blocked = blocked + 1 if not np.isfinite(sigma) else 0
            if t > MAX_SCALES * T or blocked >= MAX_BLOCKED:
                return None
            lo_seen = (t, sigma)
            # small steps first: with a schedule fixed per interval, the t_f that reach
            # may be a window (stretching t_f moves every mode change)
            t *= 1.0 + step
            step = min(2 * step, (GROWTH if growth is None else growth) - 1.0)
        lo = lo_seen if hi > start else None
    else:
        lo = None if lower is None else (float(lower), np.inf)
    if lo is None:  # shrink until the target is out of reach
        t = hi / GROWTH
        while True:
            sigma, _ = _reach(lp, t, N, schedule, budget)
            if sigma > FEASIBLE_SIGMA:
                lo = (t, sigma)
                break
            hi = t
            if t < 1e-6 * T:
                lo = (0.0, np.inf)
                break
            t /= GROWTH
    history = [lo]
    while hi - lo[0] > tf_rtol * hi:
        t = 0.5 * (lo[0] + hi)
        if len(history) >= 2 and np.isfinite(history[-2][1]) and history[-2][1] > lo[1] > 0:
            (a, sa), (b, sb) = history[-2], history[-1]
            guess = b + sb * (b - a) / (sa - sb) * (1 + 1e-3)
            if lo[0] < guess < hi:
                t = max(guess, lo[0] + 0.25 * tf_rtol * hi)
        sigma, _ = _reach(lp, t, N, schedule, budget)
        if sigma <= FEASIBLE_SIGMA:
            hi = t
            history = history[-1:]
        else:
            lo = (t, sigma)
            history.append(lo)
    budget.spend()
    solution = lp.solve(hi, N, schedule, time_limit=budget.time_limit())
    if solution is None:  # the cut rows found at hi put it out of reach: search above it
        if retries <= 0:
            return None
        again = schedule_minimum_time(lp, N, schedule, budget, tf_rtol, hi * (1 + tf_rtol),
                                      growth=growth, retries=retries - 1)
        if again is not None:
            again.lps = budget.used - used
        return again
    return ScheduleDesign(schedule, hi, lo[0], solution, budget.used - used)


def milp_schedule(lp, N_milp, lower, upper, budget, time_limit):
    """The MILP's minimum over schedules on ``N_milp`` intervals within ``[lower, upper]``.

    Returns
    -------
    (schedule, tf, tf_lower, milp) or None
        None where a MILP ran out of its ``time_limit`` (or the budget's time),
        or none reaches by ``upper``.
    """
    milp = SignMILP(lp)
    best = None
    lo, hi = lower, upper
    for _ in range(MILP_GROWTHS):  # the coarse grid may need longer than the upper guess
        found = milp.solve(hi, N_milp, time_limit)
        if isinstance(found, str):
            return None
        if found is not None:
            break
        lo, hi = hi, hi * GROWTH
    if found is None:
        return None
    best = found
    while hi - lo > MILP_RTOL * hi:
        if budget.seconds_left() is not None and budget.seconds_left() < time_limit:
            return None
        mid = 0.5 * (lo + hi)
        found = milp.solve(mid, N_milp, time_limit)
        if isinstance(found, str):
            return None
        if found is None:
            lo = mid
        else:
            hi, best = mid, found
    return best, hi, lo, milp


def improve_schedule(lp, N, design, budget, tf_rtol):
    """Move each change of mode while ``t_f`` falls (see the module notes); returns the
    best :class:`ScheduleDesign` and the number of moves kept."""
    kept = 0
    improved = True
    while improved:
        improved = False
        for change in range(1, len(design.schedule.runs())):
            for shift in (-1, 1):
                step = shift
                while True:
                    cand = design.schedule.moved(change, step)
                    if cand is None:
                        break
                    try:
                        sigma, _ = _reach(lp, design.tf * (1 - MOVE_GAIN), N, cand, budget)
                    except OutOfTime:
                        return design, kept
                    if sigma > FEASIBLE_SIGMA:
                        break
                    better = schedule_minimum_time(lp, N, cand, budget, tf_rtol, None,
                                                   known=design.tf * (1 - MOVE_GAIN))
                    if better is None or better.tf >= design.tf:
                        break
                    design, kept, improved = better, kept + 1, True
                    step = shift  # keep moving the same change the same way
                if improved:
                    break
            if improved:
                break
    return design, kept


def _creeping(lp, N, design):
    """Whether each interval's body creeps along the velocity floor: within
    ``CREEP_FLOORS`` floors at every point of the interval (False on stuck intervals and
    on the first and last)."""
    plant, sol = lp.plant, design.solution
    modes = design.schedule.array()
    cv = plant.velocity_row
    limit = CREEP_FLOORS * lp.floor
    creeping = np.zeros(N, dtype=bool)
    for k in range(1, N - 1):
        mode = int(modes[k])
        if mode == 0:
            continue
        drive = np.r_[sol.inputs[:, k], -mode * lp.m.coulomb]
        v = [cv @ sol.states[:, k]] + [cv @ (Phi @ sol.states[:, k] + Gam @ drive)
                                       for Phi, Gam in lp.flows(design.tf, N, mode)]
        creeping[k] = max(mode * np.asarray(v)) <= limit
    return creeping


def settled_schedule(lp, N, design, sticks=()):
    """The schedule the design's solution asks for: stuck on the intervals where its body
    creeps at the velocity floor (within ``CREEP_FLOORS`` floors at every point) and on
    those that overlap ``sticks``, ``(start, end)`` times at which a simulation held the
    body; None when that changes nothing."""
    modes = design.schedule.array().copy()
    dt = design.tf / N
    for start, end in sticks:
        first, last = int(np.floor(start / dt)), int(np.ceil(end / dt))
        for k in range(max(first, 1), min(last, N - 1)):
            modes[k] = 0
    modes[_creeping(lp, N, design)] = 0
    changed = not np.array_equal(modes, design.schedule.array())
    return MotionSchedule(modes) if changed else None


def reversed_schedule(lp, N, design):
    """The schedule that reverses the body where the design's body rests in mid-move:
    its creeping intervals after the first run that slides turned against that run's
    sense (the velocity floor is where the sign rows hold the solution back: the
    voice-coil motor's forward design rests at 54-63 % of ``t_f``, where the published
    optimum moves backwards); None when the body never rests in mid-move."""
    modes = design.schedule.array().copy()
    creeping = _creeping(lp, N, design)
    sliding = np.flatnonzero(modes != 0)
    if sliding.size == 0:
        return None
    creeping[:sliding[0] + 1] = False
    if not creeping.any():
        return None
    modes[creeping] = -int(modes[sliding[0]])
    return MotionSchedule(modes)
