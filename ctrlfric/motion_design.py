"""Minimum-time rest-to-rest design of any plant, with friction on any body and any motion.

:func:`design_motion` is the design of :func:`ctrlfric.design_rest_to_rest` for
the plants outside the paper's class (it is called from there): a plant in
any state basis, with electrical states or several inputs, friction on a body
named by :class:`~ctrlfric.Friction` (``velocity=``, ``input=``), and, with
``motion='any'``, a body that may stop and move backwards.

The search (``ctrlfric._lp.schedule_search``):

1. without friction, the sampled LP's minimum time (no schedule);
2. with friction, candidate schedules: forward after the shortest stuck start
   that lets the force on the body build up; with ``motion='any'`` also the
   schedule of the sampled MILP's global minimum on ``milp_samples``
   intervals (where it finishes within ``milp_seconds`` a solve), the
   forward design reversed where its body rests in mid-move, and the
   velocity signs of the frictionless design;
3. each candidate's minimum time by its LP, the best polished by moving its
   mode changes while ``t_f`` falls;
4. the design verified (:func:`~ctrlfric.simulation.verify_motion.verify_motion`).
"""

import time as _time

import numpy as np

from ._lp.budget import Budget
from ._lp.schedule import ScheduleLP
from ._lp.schedule_search import (
    MAX_SCALES,
    improve_schedule,
    milp_schedule,
    reversed_schedule,
    schedule_minimum_time,
    settled_schedule,
)
from .blas import with_design_threads
from .config import get
from .exceptions import (
    CtrlfricError,
    InfeasibleError,
    VerificationError,
    VerificationWarning,
    warn_caller,
)
from .model.friction import Friction
from .model.motion import GeneralManoeuvre
from .model.schedule import BACKWARD, FORWARD, STUCK, MotionSchedule
from .motion_result import MotionDesign
from .simulation.simulate import time_limit
from .simulation.verify_motion import verify_motion
from .validation import flag, sample_count

__all__ = ["design_motion", "MILP_SAMPLES", "MILP_SECONDS"]

#: intervals of the sign MILP (``milp_samples=``)
MILP_SAMPLES = 30
#: seconds a MILP solve may take before the search goes on without it
MILP_SECONDS = 20.0
#: rounds of settling a creeping body into stuck intervals
SETTLE_ROUNDS = 3
#: largest step of t_f upwards for a prescribed schedule (its window may be narrow)
PRESCRIBED_GROWTH = 1.05
#: relative bracket of the candidates' first searches
COARSE_RTOL = 1e-3
#: longest stuck start tried for the force on the body to build up (intervals)
MAX_STUCK_START = 64


def _frictionless_schedule(man, lp, N, budget, tf_rtol):
    """The velocity signs of the frictionless design (stuck at the start if the force
    cannot break the body away at once)."""
    free = GeneralManoeuvre(man.sys, man.final_state, man.initial_state, umax=man.umax,
                            umin=man.umin, friction=Friction(0.0, 0.0, velocity=man.friction
                                                             .velocity, input=man.friction.input)
                            if man.friction.input else None)
    free_lp = ScheduleLP(free)
    design = schedule_minimum_time(free_lp, N, MotionSchedule.constant(FORWARD, N), budget,
                                   tf_rtol, free.time_scale)
    if design is None or design.solution is None:
        return None
    v = man.plant.velocity_row @ design.solution.states
    mid = 0.5 * (v[1:] + v[:-1])
    tiny = 1e-6 * np.abs(v).max()
    modes = np.where(mid > tiny, FORWARD, np.where(mid < -tiny, BACKWARD, STUCK))
    modes[0] = STUCK
    return MotionSchedule(modes), design.tf


def _forward_start(lp, N, budget, tf_rtol, start):
    """Sliding in the sense of the move after the best stuck start: lengths 0, 1, 2, 3, 4,
    6, 8, ... intervals searched to ``COARSE_RTOL`` until the time has risen twice, the
    best searched to ``tf_rtol`` (the lengths between are left to the moves)."""
    sense = int(lp.m.direction)
    best, rises = None, 0
    plant, x0 = lp.plant, lp.m.initial_state
    rx, ru = plant.force_rows()
    # no control acts on the body at once and the force on it starts below f_s: it
    # cannot break away at t = 0, whatever t_f
    held = not np.any(ru) and sense * float(rx @ x0) < lp.m.static
    for stuck in _stuck_lengths(min(MAX_STUCK_START, N // 2)):
        if stuck == 0 and held:
            continue
        schedule = MotionSchedule([STUCK] * stuck + [sense] * (N - stuck))
        design = schedule_minimum_time(lp, N, schedule, budget, COARSE_RTOL,
                                       best.tf if best is not None else start)
        if design is None or design.solution is None:
            continue
        if best is None or design.tf < best.tf:
            best, rises = design, 0
        else:
            rises += 1
            if rises >= 2:
                break
    if best is None:
        return None
    fine = schedule_minimum_time(lp, N, best.schedule, budget, tf_rtol, None, known=best.tf,
                                 lower=best.tf_lower)
    # where the cut rows found on the way close the schedule's window, the coarse design
    # stands (its bracket is wider than tf_rtol: tf_certified is False)
    return fine if fine is not None and fine.solution is not None else best


def _stuck_lengths(limit):
    """0, 1, 2, 3, 4, 6, 8, 12, 16, ... up to ``limit``."""
    out, k = [0, 1, 2, 3], 4
    while k <= limit:
        out += [k, k + k // 2]
        k *= 2
    return [n for n in out if n <= limit]


@with_design_threads
def design_motion(sys, final_state=None, initial_state=0, *, umax, umin=None, friction=None,
                  motion="forward", num_samples=None, tf_rtol=None, velocity_epsilon=None,
                  breakaway_margin=None, max_lp_solves=None, milp=None, milp_samples=None,
                  milp_seconds=None, schedule=None):
    """Minimum-time rest-to-rest input of any plant (module notes).

    Parameters
    ----------
    sys : control.StateSpace or MassSpringChain
        Any controllable continuous-time plant.
    final_state, initial_state : array_like
        Equilibria (``initial_state`` 0 is the origin).
    umax, umin : float or sequence
        Bounds per control (a scalar for all); default ``umin = -umax``.
    friction : Friction, optional
        With ``velocity='v1', input='Ff'`` naming the body and the friction
        input (see :func:`ctrlfric.general_plant`).
    motion : {'forward', 'any'}
        ``'forward'``: the body slides only in the sense of its move (after
        a stuck start); ``'any'``: it may stop and reverse.
    num_samples : int, optional
        ``N``; default ``design.num_samples``.
    tf_rtol : float, optional
        Relative width of the certified ``t_f`` bracket of the final schedule.
    velocity_epsilon, breakaway_margin : float, optional
        As in :func:`ctrlfric.design_rest_to_rest`.
    max_lp_solves : int, optional
        LP budget (default: ``design.max_lp_solves`` times 5, since every
        schedule has a search of its own); ``design.max_seconds`` bounds the
        call's wall time.
    milp : bool, optional
        Use the sign MILP with ``motion='any'`` (default True).
    milp_samples : int, optional
        Its intervals (default ``MILP_SAMPLES``, at most ``N``).
    milp_seconds : float, optional
        Time limit of each MILP solve (default ``MILP_SECONDS``).
    schedule : MotionSchedule or sequence of {1, 0, -1}, optional
        A prescribed schedule of ``N`` intervals (forward, stuck, backward in the
        plant's own sense): its minimum time only, no search.

    Returns
    -------
    MotionDesign
        ``tf`` is certified for the design's schedule to ``tf_rtol``
        (``tf_lower`` cannot reach the target with that schedule); the
        LP's final state is exact to its absolute tolerance 1e-9 on states
        scaled by the basis-free scale ``D``, so a 1 mm and a 1 m move are
        solved alike.  ``proof`` says what else was proved: the MILP's
        global lower bound ``milp_tf_lower`` for the sampled problem on
        ``milp_samples`` intervals, or that the schedule is a local optimum.
        ``success`` is False (with a :class:`VerificationWarning`) when the
        verification fails.

    Raises
    ------
    ModelError, CtrlfricError
        See :class:`~ctrlfric.model.motion.GeneralManoeuvre`.
    InfeasibleError
        No schedule tried reaches the target by 100 ``T``.
    SolverError
        HiGHS failed, or ``design.max_seconds`` passed.
    VerificationError
        The stick-slip verification did not finish within ``design.max_seconds``,
        or would need more than ``simulate.max_substeps`` sub-steps (an input held
        over many periods of a mode the grid does not resolve).

    Examples
    --------
    The paper's two-mass chain in modal coordinates (the input enters every
    modal velocity) has the chain's minimum time:

    >>> import numpy as np, control as ct, ctrlfric as cf
    >>> chain = cf.mass_spring_chain([1.0, 1.0], 1.0)
    >>> T = np.array([[1, 1, 0, 0], [1, -1, 0, 0], [0, 0, 1, 1], [0, 0, 1, -1]]) / 2
    >>> modal = ct.similarity_transform(chain, T)
    >>> res = cf.design_motion(modal, T @ np.array([1, 1, 0, 0]), umax=1, num_samples=60)
    >>> round(res.tf, 4), res.success, res.method
    (4.2188, True, 'lp')
    """
    started = _time.perf_counter()
    man = GeneralManoeuvre(sys, final_state, initial_state, umax=umax, umin=umin,
                           friction=friction, motion=motion)
    N = sample_count(get("design.num_samples") if num_samples is None else num_samples)
    tf_rtol = get("design.tf_rtol") if tf_rtol is None else float(tf_rtol)
    if not 0 < tf_rtol < 0.1:
        raise CtrlfricError(f"tf_rtol must be in (0, 0.1), got {tf_rtol}")
    use_milp = True if milp is None else flag(milp, "milp")
    Nm = min(N, MILP_SAMPLES if milp_samples is None else sample_count(milp_samples,
                                                                         "milp_samples"))
    milp_limit = MILP_SECONDS if milp_seconds is None else float(milp_seconds)
    lp = ScheduleLP(man, velocity_epsilon=get("design.velocity_epsilon")
                    if velocity_epsilon is None else float(velocity_epsilon),
                    breakaway_margin=get("design.breakaway_margin")
                    if breakaway_margin is None else float(breakaway_margin))
    solves = 5 * get("design.max_lp_solves") if max_lp_solves is None else int(max_lp_solves)
    budget = Budget(solves, get("design.max_seconds"), start=started, what="the motion search",
                    advice="raise it, or try another num_samples")
    T = man.time_scale
    tried, milp_info = [], None
    if schedule is not None:
        best, method, proof = _prescribed(man, lp, N, schedule, budget, tf_rtol)
    elif not man.plant.frictional:
        best = schedule_minimum_time(lp, N, MotionSchedule.constant(FORWARD, N), budget,
                                     tf_rtol, T)
        proof = "the sampled LP's minimum time (no friction, no schedule)"
        method = "lp"
    else:
        best, method, proof, tried, milp_info = _search(
            man, lp, N, budget, tf_rtol, motion, use_milp, Nm, milp_limit)
    if best is None or best.solution is None:
        raise InfeasibleError(f"no schedule tried reaches the target by t_f = "
                              f"{MAX_SCALES:g} T = {MAX_SCALES * T:.4g} s (tried: "
                              f"{[name for name, _ in tried] or 'forward'}); raise umax or "
                              "allow motion='any'")
    with time_limit(budget.deadline()):  # the one time limit bounds the verification too
        best, verification, settled = _verified(man, lp, N, best, budget, tf_rtol,
                                                settle=schedule is None)
    if settled:
        method = f"{method} + settled"
    result = MotionDesign(manoeuvre=man, design=best, verification=verification,
                          method=method, proof=proof, milp=milp_info, tried=tried,
                          lp_solves=budget.used, seconds=_time.perf_counter() - started,
                          tf_rtol=tf_rtol)
    if not verification.passed:
        warn_caller(f"the design failed its verification: {'; '.join(verification.failures)}",
                    VerificationWarning)
    return result


#: without a forward design, the MILP's bracket starts this many time scales up
MAX_SCALE_GUESS = 4.0


def _search(man, lp, N, budget, tf_rtol, motion, use_milp, Nm, milp_limit):
    """The schedule search of the module notes: ``(best, method, proof, tried, milp)``."""
    T = man.time_scale
    tried, milp_info, moves = [], None, 0
    best = _forward_start(lp, N, budget, tf_rtol, T)
    if best is not None:
        tried.append(("forward", best.tf))
    method = "forward"
    candidates = []
    if motion == "any" and use_milp:
        upper = best.tf if best is not None else MAX_SCALE_GUESS * T
        found = milp_schedule(lp, Nm, 0.25 * upper, upper * (1 + 1e-9), budget, milp_limit)
        if found is not None:
            coarse, mtf, mlo, mi = found
            milp_info = {"samples": Nm, "tf": mtf, "tf_lower": mlo, "solves": mi.solves,
                         "seconds": mi.seconds}
            candidates.append(("milp", coarse.resampled(N), mtf))
    if motion == "any" and best is not None:
        rests = reversed_schedule(lp, N, best)
        if rests is not None:
            candidates.append(("reversed rests", rests, best.tf))
    if motion == "any":
        free = _frictionless_schedule(man, lp, N, budget, tf_rtol)
        if free is not None:
            candidates.append(("frictionless signs", free[0], free[1]))
    for name, candidate, guess in candidates:
        design = schedule_minimum_time(lp, N, candidate, budget, tf_rtol, guess)
        if design is not None and design.solution is not None:
            tried.append((name, design.tf))
            if best is None or design.tf < best.tf:
                best, method = design, name
    if best is not None:  # stuck where the body creeps, as the paper's stuck samples
        settled = settled_schedule(lp, N, best)
        if settled is not None:
            design = schedule_minimum_time(lp, N, settled, budget, tf_rtol, best.tf)
            if design is not None and design.solution is not None:
                tried.append(("settled", design.tf))
                if design.tf < best.tf:
                    best, method = design, f"{method} + settled"
        best, moves = improve_schedule(lp, N, best, budget, tf_rtol)
        if moves:
            method = f"{method} + moves"
    return best, method, _proof(motion, milp_info, moves), tried, milp_info


def _prescribed(man, lp, N, schedule, budget, tf_rtol):
    """The minimum time of a schedule the user gives."""
    if not man.plant.frictional:
        raise CtrlfricError("schedule= needs friction on a named body (a schedule says how "
                            "the frictional body moves)")
    schedule = schedule if isinstance(schedule, MotionSchedule) else MotionSchedule(schedule)
    if schedule.N != N:
        raise CtrlfricError(f"the schedule has {schedule.N} intervals; num_samples is {N}")
    design = schedule_minimum_time(lp, N, schedule, budget, tf_rtol, man.time_scale,
                                   growth=PRESCRIBED_GROWTH)
    return design, "given schedule", "t_f certified for the given schedule"


def _verification(man, design, N):
    grid = np.linspace(0.0, design.tf, N + 1)
    modes = design.schedule.array() if man.plant.frictional else np.ones(N, int)
    try:
        return verify_motion(man, grid, design.solution.inputs, modes)
    except CtrlfricError as err:  # a stick-slip simulation too long to run: a refusal
        raise VerificationError(f"the design at t_f = {design.tf:.6g} s cannot be "
                                f"verified: {err}") from None


def _sticks(verification):
    """``(stick, breakaway)`` time pairs of a stick-slip simulation."""
    out, start = [], None
    for t, kind in verification.nonlinear_events:
        if kind == "stick":
            start = t
        elif kind == "breakaway" and start is not None:
            out.append((start, t))
            start = None
    return out


def _verified(man, lp, N, best, budget, tf_rtol, settle=True):
    """``(design, verification, settled)``.

    Where the verification fails because the body creeps along the velocity floor, the
    design of the schedule that holds it stuck there (and where the stick-slip
    simulation held it) is made, up to ``SETTLE_ROUNDS`` times, and kept when it passes
    (``settled`` True)."""
    verification = _verification(man, best, N)
    design = best
    for _ in range(SETTLE_ROUNDS if settle else 0):
        if verification.passed or not man.plant.frictional:
            break
        settled = settled_schedule(lp, N, design, _sticks(verification))
        if settled is None:
            break
        other = schedule_minimum_time(lp, N, settled, budget, tf_rtol, design.tf)
        if other is None or other.solution is None:
            break
        design, verification = other, _verification(man, other, N)
    if verification.passed:
        return design, verification, design is not best
    return best, _verification(man, best, N) if design is not best else verification, False


def _proof(motion, milp_info, moves):
    if motion == "forward":
        return ("t_f certified for the forward schedule with the shortest stuck start; its "
                "mode changes moved to a local optimum")
    if milp_info is not None:
        return (f"global for the sampled MILP on {milp_info['samples']} intervals: no "
                f"schedule reaches by {milp_info['tf_lower']:.6g} s there; t_f certified "
                "for the polished schedule on N intervals (local in the schedule)")
    return ("local: the best of the forward and frictionless-sign schedules, its mode "
            "changes moved while t_f falls (no MILP bound)")
