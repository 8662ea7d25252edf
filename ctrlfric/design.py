"""Friction-aware minimum-time rest-to-rest design (paper Sections 2-4).

The orchestration of one design; each step has its own module:

manoeuvre (:mod:`ctrlfric.model.manoeuvre`) -> augmentation
(``ctrlfric.model.augmentation``) -> LP (``ctrlfric._lp.sampled``) -> minimum-time
search with intersample cuts (``ctrlfric._lp.search``,
``ctrlfric._lp.cuts``) -> equivalent input (``ctrlfric.model.equivalent``)
-> verification (:mod:`ctrlfric.simulation.verify`) -> :class:`~ctrlfric.DesignResult`.
"""

import numbers
import time as _time
import warnings
from dataclasses import dataclass, replace

import numpy as np

from ._lp.backends import SOLVERS
from ._lp.budget import Budget, OutOfTime
from ._lp.convex import OBJECTIVES, solve_convex
from ._lp.policy import SolvePolicy
from ._lp.rounds import CutSearch
from ._lp.sampled import RestToRestLP
from ._lp.search import MinimumTimeSearch
from .blas import with_design_threads
from .config import get
from .exceptions import (
    CtrlfricError,
    InfeasibleError,
    SamplingWarning,
    SolverError,
    VerificationError,
    warn_caller,
)
from .model.augmentation import augmentation_for
from .model.constraints import SlewRate, StateBound, split_constraints
from .model.equivalent import equivalent_control, stuck_intervals
from .model.intersample import (
    IntersampleGrid,
    fastest_period,
    points_per_interval,
    spans_half_period,
)
from .model.manoeuvre import Manoeuvre, rigid_translation
from .model.motion import MOTIONS, needs_general_design
from .motion_design import design_motion
from .result import DesignResult
from .simulation.simulate import time_limit
from .simulation.verify import verify_input
from .validation import finite_scalar, keyword_alias, parameter_names, sample_count

__all__ = ["design_rest_to_rest", "design_fixed_time", "rigid_translation", "SOLVERS"]


@dataclass(frozen=True)
class _Settings:
    """The design's numerical settings, validated (keyword, then ``config``)."""

    num_samples: int
    tf_rtol: float
    velocity_epsilon: float
    breakaway_margin: float
    solver: str
    max_lp_solves: int
    resample: int

    @classmethod
    def read(cls, num_samples, tf_rtol, velocity_epsilon, breakaway_margin, solver,
             max_lp_solves):
        N = sample_count(get("design.num_samples", num_samples))
        rtol = finite_scalar(get("design.tf_rtol", tf_rtol), "tf_rtol", positive=True)
        if rtol >= 0.1:
            raise CtrlfricError(f"tf_rtol = {rtol:g} is not a small relative tolerance; "
                                "use for instance 1e-7")
        eps = finite_scalar(get("design.velocity_epsilon", velocity_epsilon),
                            "velocity_epsilon", positive=True)
        margin = finite_scalar(get("design.breakaway_margin", breakaway_margin),
                               "breakaway_margin", nonnegative=True)
        solver = get("design.solver", solver)
        if solver not in SOLVERS:
            raise SolverError(f"unknown LP solver {solver!r}; choose one of {SOLVERS}")
        resample = get("design.resample")
        if isinstance(resample, bool) or not isinstance(resample, numbers.Integral) or \
                resample < 0:
            raise CtrlfricError("ctrlfric.config 'design.resample' (doublings of num_samples "
                                f"for a design that misses its verification) must be an "
                                f"integer >= 0, got {resample!r}")
        return cls(N, rtol, eps, margin, solver, get("design.max_lp_solves", max_lp_solves),
                   int(resample))


def _check_size(lp, N):
    """Refuse an LP that would not fit in memory (estimate of the solver's KKT system)."""
    nv = lp.tracked.size
    nnz = N * (nv * nv + 3 * nv + 4) + N * lp.condensed.size
    need = 8 * 3 * (nnz + N * (2 * nv + 2) ** 2)  # matrix, factor fill-in, copies
    limit = get("design.max_lp_bytes")
    if need > limit:
        most = int(N * limit / need)
        raise CtrlfricError(f"num_samples = {N} needs about {need / 2**30:.1f} GiB for the LP "
                            f"(limit {limit / 2**30:.1f} GiB, ctrlfric.config "
                            f"'design.max_lp_bytes'); use num_samples <= {most}")


#: the search gives up above this many times the manoeuvre's time scale
TF_MAX_FACTOR = 100.0


def _engine(lp, manoeuvre, settings, started, guess=None):
    """The design's solve policy (one budget of LPs and seconds from ``started``) and its
    ``ctrlfric._lp.rounds.CutSearch`` (from ``guess``, a final time near the minimum,
    where one is known)."""
    budget = Budget(settings.max_lp_solves, get("design.max_seconds"), start=started)
    policy = SolvePolicy(lp, budget)
    search = CutSearch(policy, num_samples=settings.num_samples,
                       time_scale=manoeuvre.time_scale, rtol=settings.tf_rtol,
                       stuck_tolerance=_stuck_tolerance(manoeuvre),
                       tf_max=TF_MAX_FACTOR * manoeuvre.time_scale,
                       coarse_samples=_coarse_samples(lp), guess=guess)
    return policy, search


#: the coarse grid has at least this many samples per state of the LP: fewer inputs than
#: final conditions reach no target at any t_f (a 30-mass chain's 60 states on 48 samples)
COARSE_SAMPLES_PER_STATE = 3


def _coarse_samples(lp):
    """``N`` of the search's coarse grid: ``design.coarse_samples``, or more for a plant
    of many states (``COARSE_SAMPLES_PER_STATE`` per state)."""
    return max(int(get("design.coarse_samples")), COARSE_SAMPLES_PER_STATE * lp.plant.nstates)


def _sampling_hint(plant, tf, N):
    """What to say when the sample interval at ``tf`` exceeds half the fastest period."""
    period = fastest_period(plant.A)
    if not spans_half_period(tf / N, period):
        return ""
    need = int(np.ceil(4 * tf / period))
    return (f"the sample interval {tf / N:.3g} s is longer than half the period of the "
            f"plant's fastest mode ({1 / period:.4g} Hz, period {period:.3g} s): the input "
            f"cannot shape that mode; num_samples >= {need} resolves it")


def _sampling_check(plant, tf, N):
    """Warn when the sample interval exceeds half the fastest mode's period."""
    hint = _sampling_hint(plant, tf, N)
    if hint:
        warn_caller(hint, SamplingWarning)


@with_design_threads
def design_rest_to_rest(sys, final_state=None, initial_state=0, *, umax, umin=None,
                        friction=None, positive=False, num_samples=None, xf=None, x0=None,
                        solver=None, tf_rtol=None, velocity_epsilon=None,
                        breakaway_margin=None, max_lp_solves=None, desensitize=None,
                        sensitivity_order=1, eliminate_rigid_body=None, robust=None,
                        constraints=None, motion="forward"):
    """Minimum-time rest-to-rest input by linear programming, the paper's equations (4)-(16).

    The input is sampled on ``N`` equal intervals (zero-order hold).  With
    friction, the frictional body's velocity is kept at least ``eps`` at the
    samples (Eq. 10) and at least ``eps`` between them wherever it slides
    (cut rows, ``ctrlfric._lp.cuts``), which makes the friction the
    constant bias ``f_c`` of Eq. (4); the first input breaks the body away
    (Eq. 11), and so does every input that restarts it after stiction.
    Without friction the same call solves the classic time-optimal LP.  The
    smallest ``t_f`` is searched with ``N`` fixed.

    Parameters
    ----------
    sys : control.StateSpace or MassSpringChain
        Continuous plant whose single input enters one velocity equation
        (friction is collocated with the input).
    final_state : array_like
        Target state ``x(t_f)`` (alias ``xf``); see :func:`rigid_translation`.
    initial_state : array_like or 0, optional
        Initial state (alias ``x0``); 0 is rest at the origin.
    umax : float
        Largest input force ``u^p`` (Eq. 13).
    umin : float, optional
        Smallest input force; default ``-umax`` (Eq. 13).
    friction : Friction, optional
        Static and Coulomb friction on the input's body; None is frictionless.
    positive : bool, optional
        Positive-pulse design: inputs only in the direction of motion,
        ``0 <= u <= umax`` (Eq. 16).
    num_samples : int, optional
        ``N``; default ``config.defaults['design.num_samples']`` (400).  A
        frictional design that misses its verification (the body creeping
        backwards between samples, a stuck phase or a mode the grid resolves
        coarsely), and a search that finds no input on ``N`` samples, are
        designed again at ``2 N`` and ``4 N``
        (``config.defaults['design.resample']`` doublings, 0 for none) within
        the call's time limit; ``resampled_from`` of the result lists the
        counts that missed, its ``message`` says why, and a refusal names
        every ``N`` tried.
    solver : {'auto', 'clarabel', 'highs'}, optional
        LP backend.  ``'auto'`` (the default) solves the LPs in the paper's
        condensed form (in blocks of about ``sqrt(N)`` samples, the sample
        rows generated) by HiGHS's warm-started dual simplex
        (``ctrlfric._lp.condensed``), and an LP in the banded form by
        Clarabel's interior point (``ctrlfric._lp.sampled``) where HiGHS fails,
        calls it infeasible or its vertex leaves the bounds; ``'clarabel'``
        and ``'highs'`` solve every LP banded (``ctrlfric._lp.backends``).
        ``DesignResult.solver`` names the backend of the design's LP:
        ``'highs-condensed'``, ``'clarabel'`` or ``'highs'``.
    tf_rtol : float, optional
        Relative tolerance of the minimum-time search (default 1e-7; the
        final time then sits so close to the minimum that the interior-point
        solution is clean bang-bang).
    velocity_epsilon : float, optional
        ``eps`` of Eq. (10) relative to ``L / T`` (``L`` the move length,
        ``T`` the larger of the rigid-body time and half the slowest mode's
        period); default 1e-6.
    breakaway_margin : float, optional
        ``eps`` of Eq. (11) relative to ``max|u|``; default 1e-6.
    max_lp_solves : int, optional
        Budget of LP solves for the search, cut rounds included (default 200).
    desensitize : str or list of str, optional
        Parameters to be insensitive to (Section 5): ``'k'`` (every spring,
        as in the paper), ``'k1'``, ``'m2'``, ``'c1'`` or a comma-separated
        list.  Their normalised sensitivity states (see
        :func:`ctrlfric.augment_sensitivity`) must vanish at ``t_f``.
    sensitivity_order : {1, 2}, optional
        2 also zeroes the second-order sensitivities (wider band).
    eliminate_rigid_body : bool, optional
        Use the paper's reduced sensitivity model (Eqs. 19-20, 24-25);
        default: wherever it is valid (spring and damper parameters).
    robust : RangeRobustness, optional
        Range-robust design: the residual of the plant with the parameter
        scaled by each factor is bounded by the tolerance (multi-model LP,
        :mod:`ctrlfric.model.robust`).  Cannot be combined with ``desensitize``.
    motion : {'forward', 'any'}, optional
        ``'forward'`` (the default) keeps the frictional body moving in the
        sense of the move, the paper's class; ``'any'`` lets it stop and move
        backwards (a schedule search with the sign MILP,
        :func:`ctrlfric.design_motion`, which returns a
        :class:`~ctrlfric.MotionDesign`).  Plants outside the paper's class
        (several inputs or bounds per input, friction placed by
        ``Friction(velocity=..., input=...)``, an input that does not push one
        body, as in a modal basis or a motor with its current as a state) are
        designed by :func:`ctrlfric.design_motion` too, with either motion.
    constraints : list, optional
        User constraints (:mod:`ctrlfric.model.constraints`):
        :class:`~ctrlfric.StateBound` (also :func:`~ctrlfric.deflection_limit`,
        :func:`~ctrlfric.velocity_limit`) and :class:`~ctrlfric.SlewRate` are
        rows of the same LP and keep the fast search; state bounds hold at
        the samples and between them (cuts), to ``1e-6`` of the bound's
        scale.  Callables ``f(x, u, t) -> list of cvxpy.Constraint`` (``x``
        the states in physical units, shape ``(nstates, N + 1)``, ``u`` the
        ``N`` inputs, ``t`` the sample times) make the search continue
        through cvxpy from the LP's minimum time (25 % steps, then bisection
        to ``tf_rtol``: 30 to 40 cvxpy solves, seconds instead of a tenth of
        one); they hold at the samples only, where the verification
        evaluates them on the independently propagated states.

    Returns
    -------
    DesignResult or MotionDesign
        A :class:`~ctrlfric.MotionDesign` for the plants and motions of
        ``motion`` above.  For a :class:`DesignResult`:
        ``tf`` exceeds the sampled minimum time by at most ``tf_rtol * tf``;
        the LPs are solved on states scaled by ``L`` and ``L / T`` and
        inputs scaled by ``max|u|``, whatever the move's size.  With
        ``solver='auto'`` the design's input is a simplex vertex solved
        again from its rows, and its final-state error (independently
        propagated) is 3e-14 to 1.4e-13 of the move length on the paper's
        20 designs at N = 400; a banded LP (``'clarabel'``, or a grid handed
        over) is solved to an absolute tolerance of 1e-12 (its search LPs to
        1e-10), typically 1e-10 to 1e-8, at most 3e-7 seen (a desensitized
        design with cut rows).  The verification accepts up to 1e-6.
        ``success`` is False (with a :class:`VerificationWarning`) when any
        independent check misses its threshold (listed in
        :func:`ctrlfric.simulation.verify.verify_input`: ``1e-6 L`` in the stick-slip
        simulation, ``1e-3 L`` for designs that hold the body stuck).
        ``tf_certified`` is False when solver trouble or the LP budget left
        the minimum bracketed more widely than ``tf_rtol`` (``tf_lower``), when
        the breakaway rows of a stiction design leave it so (``tf_lower`` is
        then the lower end of the LP without them: no input faster than
        ``tf_lower``, stopping or not, meets the velocity and bound rows),
        and when the sample interval exceeds half the fastest mode's period
        (with a :class:`SamplingWarning`: feasibility is not monotone in
        ``t_f`` there, so no bracket is a certificate).

    Raises
    ------
    ModelError, NonCollocatedError
        Bad plant or friction.
    CtrlfricError
        Bad bounds, states, settings or sample count (also one whose LP
        would not fit in ``design.max_lp_bytes``); ``umax`` not above the
        static friction; ``umin > 0`` with friction.
    TypeError
        A state given under both of its names (``final_state`` and ``xf``).
    InfeasibleError
        No final time up to 100 ``T`` reaches the target (the message says
        what was tried), or the LP budget ran out.
    SolverError
        Unknown solver, or the LP solvers failed (Clarabel, then HiGHS), or
        ``design.max_seconds`` passed.
    VerificationError
        The design's stick-slip check would take more than
        ``simulate.max_substeps`` sub-steps (the message names the
        ``num_samples`` that resolves the plant's fastest mode), or did not
        finish within ``design.max_seconds`` (the one time limit of the call,
        verification included).

    Warns
    -----
    SamplingWarning
        The sample interval exceeds half the fastest mode's period.
    VerificationWarning
        The design failed its verification (``success`` is False).

    Notes
    -----
    A move in the negative direction is solved as the mirrored positive move.
    Where the LP holds the body at ``eps`` (stiction) the equivalent input of
    Eq. (15) is formed; it is the input that the nonlinear verification runs.
    The input is switched off there only when the spring force stays within
    ``(1 - 1e-3) f_s`` over the whole interval (``equivalent.hold_margin``;
    the paper warns that switching off near the bound lets the body move),
    and the LP input is kept where the body comes to rest within an
    interval.

    ``ctrlfric._lp.cuts.find_cuts`` (and, for state bounds,
    ``find_bound_cuts``) checks every reach LP's solution on the design's
    grid between the samples, during the search: violated points and weak
    restarts become LP rows at once and the reach LP is solved again at the
    same ``t_f``, so the search certifies its bracket on the LP with the
    cuts (upper points found before a cut are found again; lower ones stay
    valid, since cuts only remove inputs).  With ``solver='auto'`` the
    state-bound points enter within the simplex solve itself, next to the
    generated sample rows, once the reach value is within ``1e-3`` of 1
    (and in every exact LP): the basis stays warm and no LP is rebuilt.
    The certified solution is checked once more; cuts found there start
    another search from the last lower bound.  Up to 8 rounds each
    (``cut_rounds`` counts all of them).

    Examples
    --------
    >>> import ctrlfric as cf
    >>> sys = cf.mass_spring_chain([1, 1], 1.0)
    >>> res = cf.design_rest_to_rest(sys, [1, 1, 0, 0], umax=1, num_samples=200)
    >>> round(res.tf, 2), len(res.switch_times)
    (4.22, 3)
    """
    started = _time.perf_counter()
    final_state = keyword_alias(final_state, xf, "final_state", "xf")
    initial_state = keyword_alias(initial_state, x0, "initial_state", "x0", default=0)
    if motion not in MOTIONS:
        raise CtrlfricError(f"motion must be one of {MOTIONS}, got {motion!r}")
    if motion == "any" or needs_general_design(sys, friction, umax, umin):
        _refuse_for_general(positive=positive, solver=solver, desensitize=desensitize,
                            robust=robust, constraints=constraints)
        return design_motion(sys, final_state, initial_state, umax=umax, umin=umin,
                             friction=friction, motion=motion, num_samples=num_samples,
                             tf_rtol=tf_rtol, velocity_epsilon=velocity_epsilon,
                             breakaway_margin=breakaway_margin, max_lp_solves=max_lp_solves)
    manoeuvre = Manoeuvre(sys, final_state, initial_state, umax=umax, umin=umin,
                          friction=friction, positive=positive)
    settings = _Settings.read(num_samples, tf_rtol, velocity_epsilon, breakaway_margin,
                              solver, max_lp_solves)

    def design_at(N, guess=None):
        at = replace(settings, num_samples=N)
        augmentation, lp, user, callables = _problem(manoeuvre, at, desensitize, robust,
                                                     sensitivity_order, eliminate_rigid_body,
                                                     constraints)
        policy, cut_search = _engine(lp, manoeuvre, at, started, guess)
        search = _search(cut_search, manoeuvre, callables)
        return _result(manoeuvre, augmentation, policy, search, at, started,
                       cut_search.rounds, user + callables, "time")

    return _resampled(design_at, manoeuvre, settings.num_samples, settings.resample)


@with_design_threads
def design_fixed_time(sys, final_state=None, tf=None, initial_state=0, *, umax, umin=None,
                      friction=None, positive=False, objective="fuel", constraints=None,
                      num_samples=None, xf=None, x0=None, solver=None, velocity_epsilon=None,
                      breakaway_margin=None, desensitize=None, sensitivity_order=1,
                      eliminate_rigid_body=None):
    """Rest-to-rest input at a given final time that minimises fuel, peak force or energy.

    The same sampled problem as :func:`design_rest_to_rest` (Eqs. 4-16 with
    the friction constraints, the intersample cuts and the user's
    ``constraints``) at a fixed ``tf``, with the target reached exactly and
    an objective over the input samples, solved through cvxpy
    (``ctrlfric._lp.convex``):

    * ``'fuel'``: ``sum |u_k| dt`` (an LP);
    * ``'peak'``: ``max |u_k|`` (an LP);
    * ``'energy'``: ``sum u_k^2 dt`` (a QP, Clarabel).

    Parameters
    ----------
    sys : control.StateSpace or MassSpringChain
    final_state : array_like
        Target state (alias ``xf``).
    tf : float
        Final time (s); at least the minimum time of
        :func:`design_rest_to_rest` (at the minimum time every objective has
        the same, single solution).
    initial_state : array_like or 0, optional
        Initial state (alias ``x0``).
    umax, umin, friction, positive, num_samples, velocity_epsilon, breakaway_margin
        As in :func:`design_rest_to_rest`.
    objective : {'fuel', 'peak', 'energy'}
    constraints : list, optional
        :class:`~ctrlfric.StateBound`, :class:`~ctrlfric.SlewRate` and cvxpy
        callables ``f(x, u, t)`` (:mod:`ctrlfric.model.constraints`).
    solver : str, optional
        cvxpy solver name (default Clarabel).
    desensitize, sensitivity_order, eliminate_rigid_body
        As in :func:`design_rest_to_rest`.

    Returns
    -------
    DesignResult
        ``objective`` names the objective, ``tf_certified`` is False and
        ``tf_lower`` NaN (the time is given, not minimised); verified like
        every design.

    Raises
    ------
    InfeasibleError
        No input reaches the target at ``tf`` (it is below the minimum time,
        or the constraints exclude every input).
    CtrlfricError
        Bad arguments, as in :func:`design_rest_to_rest`, or an unknown
        objective.
    VerificationError
        As in :func:`design_rest_to_rest`.

    Examples
    --------
    >>> import ctrlfric as cf
    >>> sys = cf.mass_spring_chain([1.0], [])
    >>> res = cf.design_fixed_time(sys, [1.0, 0.0], 3.0, umax=1, objective="fuel",
    ...                            num_samples=60)
    >>> res.success, [round(float(t), 2) for t in res.switch_times]  # bang-off-bang
    (True, [0.38, 2.62])
    """
    started = _time.perf_counter()
    manoeuvre = Manoeuvre(sys, keyword_alias(final_state, xf, "final_state", "xf"),
                          keyword_alias(initial_state, x0, "initial_state", "x0", default=0),
                          umax=umax, umin=umin, friction=friction, positive=positive)
    if objective not in OBJECTIVES:
        raise CtrlfricError(f"objective must be one of {OBJECTIVES}, got {objective!r}")
    if tf is None:
        raise CtrlfricError("give tf, the final time of the fixed-time design")
    tf = finite_scalar(tf, "tf", positive=True)
    settings = _Settings.read(num_samples, None, velocity_epsilon, breakaway_margin, None,
                              None)
    N = settings.num_samples
    augmentation, lp, user, callables = _problem(manoeuvre, settings, desensitize, None,
                                                 sensitivity_order, eliminate_rigid_body,
                                                 constraints)

    policy, cut_search = _engine(lp, manoeuvre, settings, started)

    def solve(*_):
        policy.budget.spend()
        sol = solve_convex(lp, tf, N, manoeuvre, callables, objective=objective, solver=solver)
        return MinimumTimeSearch(tf=tf, lower=np.nan, solution=sol, lp_solves=1,
                                 history=[(N, tf, 1.0)])

    search, rounds = cut_search.with_cuts(solve, solve)
    _sampling_check(manoeuvre.plant, tf, N)
    return _result(manoeuvre, augmentation, policy, search, settings, started, rounds,
                   user + callables, objective, solver=f"cvxpy:{solver or 'CLARABEL'}")


def _resampled(design_at, manoeuvre, N, doublings):
    """The design at ``N`` samples, designed again at ``2 N``, ``4 N`` ... (up to
    ``doublings``, ``design.resample``) while the search refuses or a frictional design
    misses its verification.

    The stick-slip model and the sampled LP differ between the samples: a body
    that creeps backwards by 1e-8 L between two samples, a stuck phase whose
    spring force the grid resolves coarsely, a mode the sample interval spans.
    A finer grid resolves them, and it has inputs a coarser one lacks: a
    search that finds no input on ``N`` samples (no ``t_f`` up to 100 ``T``,
    a velocity it cannot keep positive, its LP budget spent) may find one on
    ``2 N``.  A grid after one that gave a design starts its search at that
    design's ``t_f`` (``design_at(N, guess)``: no coarse grids; the minimum on
    ``2 N`` is at most that on ``N`` and near it).  The first verified design is
    returned; where none is, the last one (``success`` False); where every grid
    refuses, the refusal of the requested one, naming the others.
    ``resampled_from`` of the result lists the sample counts tried before its
    own; the warnings are those of the design returned.  The time limit of the
    whole call ends the doublings, and so does an LP too large for memory.
    """
    tried, result, first = [], None, None
    for doubling in range(doublings + 1):
        refusal = None
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            try:
                attempt = design_at(N, None if result is None else result.tf)
            except (InfeasibleError, SolverError, VerificationError) as err:
                refusal = err
            except CtrlfricError as err:  # the LP would not fit in memory: no finer grid
                if first is None and result is None:
                    raise
                refusal = err
        if refusal is not None:
            if first is None and result is None:
                first, first_warnings = refusal, caught
            tried.append((N, "found no input"))
            if isinstance(refusal, OutOfTime) or not _resamplable(refusal) or \
                    result is not None:
                break
            N *= 2
            continue
        result, kept = attempt, caught
        if result.success or manoeuvre.friction is None or doubling == doublings:
            break
        tried.append((N, "missed the verification"))
        N *= 2
    if result is None:  # every grid refused: the requested one's refusal, with its warnings
        _warn_again(first_warnings)
        if len(tried) > 1:
            raise type(first)(f"{first} (designed again at N = "
                              f"{', '.join(str(n) for n, _ in tried[1:])}: no input "
                              "either)") from None
        raise first
    before = [(n, why) for n, why in tried if n != result.num_samples]
    result.resampled_from = tuple(n for n, _ in before)
    if before:
        result.message += (f" (designed at N = {result.num_samples}; "
                           + ", ".join(f"N = {n} {why}" for n, why in before) + ")")
    _warn_again(kept)
    return result


def _resamplable(refusal):
    """A refusal that a finer grid may overturn: not a bad input, not the time limit, not
    a stick-slip check too long to run (its length is set by ``t_f`` and the fastest mode,
    not by ``N``; its message names the ``N`` that resolves the mode)."""
    return isinstance(refusal, (InfeasibleError, SolverError)) and \
        "time limit" not in str(refusal)


def _warn_again(caught):
    """Issue the recorded warnings ``caught`` again, at the user's call (each once)."""
    for message, category in dict.fromkeys((str(w.message), w.category) for w in caught):
        warn_caller(message, category)


def _refuse_for_general(**options):
    """The options of the paper's class that the general design does not have yet."""
    given = [name for name, value in options.items() if value not in (None, False, ())]
    if given:
        raise CtrlfricError(f"{', '.join(given)} {'is' if len(given) == 1 else 'are'} not "
                            "available for plants outside the paper's class or with "
                            "motion='any' (cf.design_motion); design the paper's chain with "
                            "motion='forward', or leave them out")


def _problem(manoeuvre, settings, desensitize, robust, sensitivity_order, eliminate_rigid_body,
             constraints):
    """The augmentation, the LP (checked for size) and the user's constraints of a design."""
    augmentation = augmentation_for(manoeuvre, parameter_names(desensitize), robust,
                                    sensitivity_order=sensitivity_order,
                                    eliminate_rigid_body=eliminate_rigid_body)
    user, callables = _user_constraints(manoeuvre, constraints)
    lp = _lp(manoeuvre, augmentation, settings, user)
    _check_size(lp, settings.num_samples)
    return augmentation, lp, user, callables


def _stuck_tolerance(manoeuvre):
    """Velocity above the floor below which the body counts as stuck (physical units)."""
    return get("equivalent.stuck_tolerance") * manoeuvre.length / manoeuvre.time_scale


def _user_constraints(manoeuvre, constraints):
    """The state bounds and slew rates (checked at the end states), and the callables."""
    bounds, slews, callables = split_constraints(constraints)
    for bound in bounds:
        c = bound.vector(manoeuvre.sys.state_labels)
        for name, x in (("initial", manoeuvre.initial_state), ("final", manoeuvre.final_state)):
            value = float(c @ x)
            if not bound.lower <= value <= bound.upper:
                raise CtrlfricError(f"the {name} state violates {bound.name!r}: its value "
                                    f"{value:g} is outside [{bound.lower:g}, {bound.upper:g}]")
    return bounds + slews, callables


def _lp(manoeuvre, augmentation, settings, user):
    """The LP of the manoeuvre with the user's state bounds (mirrored) and slew rate."""
    nx = augmentation.plant.nstates
    rows = []
    for bound in user:
        if isinstance(bound, StateBound):  # c . x = (direction c) . x_mirrored
            c = np.zeros(nx)
            c[:manoeuvre.plant.nstates] = manoeuvre.mirror(bound.vector(
                manoeuvre.sys.state_labels))
            rows.append((c, bound.lower, bound.upper))
    slews = [b.max_change for b in user if isinstance(b, SlewRate)]
    return RestToRestLP.for_manoeuvre(
        manoeuvre, augmentation, velocity_epsilon=settings.velocity_epsilon,
        breakaway_margin=settings.breakaway_margin, solver=settings.solver,
        tol=get("design.solver_tol"), exact_tol=get("design.exact_solver_tol"),
        state_bounds=rows, slew_rate=min(slews) if slews else None)


def _result(manoeuvre, augmentation, policy, search, settings, started, cut_rounds,
            constraints, objective, solver=None):
    """Equivalent input, verification and the :class:`DesignResult` of a search."""
    N, lp = settings.num_samples, policy.lp
    solution = search.solution
    if objective == "time" and not any(callable(c) for c in constraints):
        # (the cvxpy problems of callables and objectives are not the LP: left as solved)
        solution, tries = policy.vertex(solution)
        if tries:
            search.solution, search.tf = solution, solution.tf
    lp_solves = policy.budget.used
    stuck, arriving, u_eq = _equivalent_input(manoeuvre, lp, solution, N)
    design_seconds = _time.perf_counter() - started
    time = np.linspace(0.0, search.tf, N + 1)
    nx = manoeuvre.plant.nstates
    checked = _time.perf_counter()
    try:
        with time_limit(policy.budget.deadline()):  # the call's one time limit
            verification = verify_input(manoeuvre, time, manoeuvre.mirror(solution.inputs),
                                        manoeuvre.mirror(u_eq), stuck=stuck,
                                        constraints=constraints)
    except CtrlfricError as err:  # the stick-slip simulation is too long, or took too long
        hint = _sampling_hint(manoeuvre.plant, search.tf, N)
        raise VerificationError(f"the design at t_f = {search.tf:.6g} s cannot be verified: "
                                f"{err}" + (f"; {hint}" if hint else "")) from None
    # where the sample interval spans half the fastest period, feasibility is not monotone
    # in t_f (a random 2-mass chain at N = 100: feasible at 1.107-1.1125 s, infeasible at
    # 1.113-1.1165 s, feasible again from 1.117 s): a bracket certifies nothing there
    # (and a design that fails its verification certifies nothing either)
    certified = objective == "time" and bool(
        search.tf - search.lower <= 1.01 * settings.tf_rtol * search.tf) and \
        not _sampling_hint(manoeuvre.plant, search.tf, N) and verification.passed
    return DesignResult(
        manoeuvre=manoeuvre, augmentation=augmentation, search=search,
        verification=verification, num_samples=N,
        inputs=manoeuvre.mirror(solution.inputs), inputs_equivalent=manoeuvre.mirror(u_eq),
        states=manoeuvre.mirror(solution.states[:nx]),
        augmented_states=manoeuvre.mirror(solution.states[nx:]), stuck=stuck,
        arriving=arriving, lp_solves=lp_solves, cut_rounds=cut_rounds,
        tf_certified=certified, design_seconds=design_seconds,
        verify_seconds=_time.perf_counter() - checked,
        solver=solver or solution.backend or settings.solver,
        velocity_epsilon=lp.velocity_floor, constraints=constraints, objective=objective)


def _search(cut_search, manoeuvre, callables=()):
    """The minimum-time search with cuts (then with the cvxpy callables); refusals name a
    too-coarse sampling."""
    plant, N = manoeuvre.plant, cut_search.N
    try:
        search = cut_search.run(manoeuvre, callables)
    except (InfeasibleError, SolverError) as err:
        hint = _sampling_hint(plant, manoeuvre.time_scale, N)
        if hint:
            raise type(err)(f"{err}; {hint}") from None
        raise
    _sampling_check(plant, search.tf, N)
    return search


def _equivalent_input(manoeuvre, lp, solution, N):
    """Stuck intervals, arrivals and the equivalent input of Eq. (15) (mirrored problem)."""
    if manoeuvre.friction is None:
        none = np.zeros(N, dtype=bool)
        return none, none.copy(), solution.inputs.copy()
    plant, friction = manoeuvre.plant, manoeuvre.friction
    stuck, arriving = stuck_intervals(solution.states[plant.velocity_index],
                                      lp.velocity_floor, _stuck_tolerance(manoeuvre))
    x = solution.states[:plant.nstates]
    spring = plant.applied_force(x, 0.0)
    peak = extremes = None
    if stuck.any():  # the spring force between the samples too (the LP's body only creeps)
        dt = solution.tf / N
        grid = IntersampleGrid(plant.A, plant.B, row=plant.A[plant.velocity_index] /
                               plant.input_gain)
        inner = grid.velocities(x, solution.inputs, friction.coulomb, dt,
                                points_per_interval(dt, grid.period))
        peak = np.abs(inner).max(axis=0)
        extremes = inner.min(axis=0), inner.max(axis=0)
    # under a slew rate the LP input stays on where it holds the body: Eq. (15)'s switch-off
    # is a jump of up to f_s in the applied input
    u_eq = equivalent_control(solution.inputs, stuck, friction,
                              spring_force=spring, hold_margin=get("equivalent.hold_margin"),
                              spring_peak=peak, keep_holding=lp.slew_rate is not None,
                              spring_range=extremes)
    return stuck, arriving, u_eq
