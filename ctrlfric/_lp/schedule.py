"""The sampled LP of a general plant with a prescribed motion schedule.

For a :class:`~ctrlfric.model.motion.GeneralManoeuvre`, a final time ``t_f``, ``N``
equal hold intervals and a :class:`~ctrlfric.model.schedule.MotionSchedule`, the
rest-to-rest problem is linear (friction is known on every interval):

* dynamics (Eq. 4, per interval): sliding in sense ``s``, the ZOH model of
  ``(A, [B, b_f])`` with the friction input ``-s f_c`` (the bias of Eq. 7);
  stuck, the clamped model ``(P A, P B)`` of :mod:`ctrlfric.model.general`;
* sign rows (Eq. 10 generalised): ``s v >= eps`` at the samples inside a
  sliding run and at ``MIN_POINTS``-or-more points inside every sliding
  interval; ``v = 0`` at each sample where the mode changes;
* breakaway (Eq. 11) where a sliding run starts: ``s u_s >= f_s + margin``
  (``>= f_s`` where no control acts on the body directly: the force on it is
  then continuous, at most ``f_s`` at the end of a stuck run, and the body
  breaks away as it reaches ``f_s``);
* stiction (Eq. 15's condition) on stuck intervals: ``|u_s| <= f_s`` at the
  samples and the points between them;
* bounds per control (Eq. 13); ``x_0`` and ``x_N`` fixed (Eq. 5).

The LP's variables are the scaled inputs and the final state's error ``sigma``
only: with the schedule fixed, the state at every sample is an affine function of
the inputs before it (``z_k = a_k + Z_k w``, the product of the modes' flows), so
every row is written on the inputs (:func:`_condensed`; lower-triangular, as the
plant is causal).  Inputs are scaled by their spans, states by the
``variable_scale`` ``D`` of :class:`~ctrlfric.model.motion.GeneralManoeuvre`
before the rows are formed, ``sigma`` in its accuracy scale (``state_scale``);
velocity rows are divided by the largest ``|c_v D|`` and force rows by ``f_s``,
and the LP is solved by HiGHS's dual simplex with absolute tolerance ``tol``
(1e-9 by default; the interior point where the simplex stalls past
``SIMPLEX_ITERATIONS_PER_SIZE``).  Each row holds to ``tol`` whatever the size of
the move, and the input's own final state meets ``sigma`` to that and to the
accuracy of the flows (:func:`ctrlfric.model.exponential.zoh_flows`: 3e-8 of
``D`` on a stiff 2-mass chain in a random basis at N = 45).  Without the state
variables and their ``N n`` equations the LP is ``n + 1`` times smaller: one
LP of a 10-mass chain at N = 400 took 7.3 s with them and takes 0.23 s.  What a
user gets is the verification's figure,
:func:`ctrlfric.simulation.verify_motion.verify_motion`'s propagation of the input
within ``verify.linear_rtol`` (1e-6 of ``D``).
"""

from dataclasses import dataclass
from time import perf_counter

import numpy as np
import scipy.sparse as sp
from scipy.optimize import minimize_scalar

from ..exceptions import SolverError
from ..model.exponential import zoh_flows
from ..model.intersample import MAX_POINTS, POINTS_PER_PERIOD, fastest_period
from ..model.schedule import STUCK
from .backends.highs import solve_standard
from .backends.standard_form import LinearProgram, run_standard
from .budget import OutOfTime

__all__ = ["ScheduleLP", "ScheduleSolution", "FEASIBLE_SIGMA", "sign_cut_limit"]

#: a final-state error (scaled by D) up to this counts as reaching the target
FEASIBLE_SIGMA = 1e-9
#: fewest points per interval of the sign and stiction rows
MIN_ROW_POINTS = 2
#: points per interval at which a solution is checked for cuts
CUT_POINTS = 64
#: an interval whose body velocity stays within this many velocity floors creeps (it is
#: settled into a stuck interval: ``ctrlfric._lp.schedule_search.settled_schedule``)
CREEP_FLOORS = 100.0
#: a creeping interval is cut only where its velocity dips below this many floors
#: against its sense: the cut rounds chased sub-floor dips of 1.4 floors (1e-7 of the
#: move's speed) through 12 rounds of 130-330 cuts on a 2-mass chain in a random basis
#: at N = 400; the design settles such intervals into stuck ones, and the
#: verification judges the travel against the schedule of those that stay (1e-6 L)
CREEP_DIP = 10.0
#: rounds of cuts at one t_f
MAX_CUT_ROUNDS = 12
#: fractions of an interval cut together with its worst point: with the worst point and
#: the extreme next to it alone, a 5-mass chain in a random basis at N = 400 went through
#: 12 rounds of 40-65 cuts each (the dip moved between the new points, 30 floors deep)
SPREAD = tuple(np.arange(1, 8) / 8)
#: the dual simplex's iterations per row and column before the interior point takes over:
#: HiGHS's dual simplex stalled for a whole 60 s budget on one 88-interval schedule LP (a
#: 4-mass chain in a random basis) that it solves in 1,100-1,200 iterations at the t_f
#: around it, and that the interior point solves in 0.07 s
SIMPLEX_ITERATIONS_PER_SIZE = 5


def _row_points(dt, period):
    """Points per interval of the sign and stiction rows: ``POINTS_PER_PERIOD`` a period of
    the fastest mode, at least ``MIN_ROW_POINTS`` (the cuts of :meth:`ScheduleLP.add_cuts`
    check ``CUT_POINTS`` more)."""
    if not np.isfinite(period):
        return MIN_ROW_POINTS
    return int(min(max(np.ceil(POINTS_PER_PERIOD * dt / period), MIN_ROW_POINTS), MAX_POINTS))


def _highs(method, max_iterations=None, presolve=True):
    """HiGHS by ``method`` in the interface of ``solve_standard``."""
    return lambda lp, tol, **kw: solve_standard(lp, tol, method=method, presolve=presolve,
                                                max_iterations=max_iterations, **kw)


@dataclass
class ScheduleSolution:
    """A feasible point of the schedule LP, in physical units.

    ``inputs`` has shape ``(m, N)``, ``states`` ``(n, N + 1)``, ``friction``
    the friction force of each interval (None on stuck ones).
    """

    tf: float
    inputs: np.ndarray
    states: np.ndarray
    friction: list


class ScheduleLP:
    """The LP of one manoeuvre for given ``(t_f, N, schedule)``; see the module notes.

    Parameters
    ----------
    manoeuvre : GeneralManoeuvre
    velocity_epsilon : float
        ``eps`` of the sign rows relative to ``L / T``.
    breakaway_margin : float
        Margin of Eq. (11) relative to ``f_s`` (at least ``1e-9`` of the
        largest control span's force).
    tol : float
        HiGHS's primal and dual feasibility tolerance (absolute, scaled units).
    """

    def __init__(self, manoeuvre, *, velocity_epsilon=1e-6, breakaway_margin=1e-6, tol=1e-9):
        self.m = manoeuvre
        plant = manoeuvre.plant
        self.plant = plant
        self.tol = float(tol)
        self.D = manoeuvre.variable_scale
        #: the final-state rows measure the error in the accuracy scale ``state_scale``
        self.final_weight = manoeuvre.variable_scale / manoeuvre.state_scale
        self.span = manoeuvre.span
        self.floor = velocity_epsilon * manoeuvre.length / manoeuvre.time_scale
        self.margin = breakaway_margin * max(manoeuvre.static, 1e-300)
        self.period = fastest_period(plant.A)
        self._flows = {}
        self.solves = 0
        #: cut points: (N, k) -> the fractions of interval k with a row
        self.cuts = {}

    # -- discretisation ---------------------------------------------------------------
    def flows(self, tf, N, mode):
        """``[(Phi, Gamma)]`` at the points ``j dt / P`` (``j = 1..P``) of one mode, with
        ``Gamma`` over ``[controls, friction]`` (stuck: the clamped model, friction 0)."""
        dt = tf / N
        key = (round(tf, 15), N, mode)
        hit = self._flows.get(key)
        if hit is None:
            plant = self.plant
            P = _row_points(dt, self.period) if plant.frictional else 1
            taus = dt * np.arange(1, P + 1) / P
            A, B = self._model(mode)
            hit = zoh_flows(A, B, taus)
            if len(self._flows) > 256:
                self._flows.clear()
            self._flows[key] = hit
        return hit

    # -- the LP -----------------------------------------------------------------------
    def build(self, tf, N, schedule):
        """The ``ctrlfric._lp.backends.standard_form.LinearProgram`` over the scaled inputs
        and the final error, ``[w_0, ..., w_{N-1}, sigma]`` (the states eliminated:
        :meth:`_rows_at` lists each sample's rows on ``(z_k, w_k)``, :func:`_condensed`
        writes them on the inputs)."""
        plant = self.plant
        modes = schedule.array() if plant.frictional else np.ones(N, int)
        steps = [self._step(tf, N, int(mode)) for mode in modes]
        memo = {}  # the rows of a sample depend on its mode, the one before and its cuts
        rows = []
        for k in range(N):
            cuts = self.cuts.get((N, k))
            key = (int(modes[k]), int(modes[k - 1]) if k else None,
                   tuple(sorted(cuts)) if cuts else ())
            if key not in memo:
                memo[key] = _merged(self._rows_at(tf, N, modes, k))
            rows.append(memo[key])
        D = self.D
        A_eq, b_eq, A_ub, b_ub = _condensed(steps, rows, self.m.initial_state / D,
                                            self.final_weight, self.m.final_state / D)
        nw = N * plant.ncontrols
        c = np.zeros(nw + 1)
        c[nw] = 1.0
        m, s = self.m, self.span
        return LinearProgram(c=c, A_eq=A_eq, b_eq=b_eq, A_ub=A_ub, b_ub=b_ub,
                             lb=np.r_[np.tile(m.umin / s, N), 0.0],
                             ub=np.r_[np.tile(m.umax / s, N), np.inf])

    def _step(self, tf, N, mode):
        """``(Pz, Gw, const)`` of one interval: ``z_{k+1} = Pz z_k + Gw w_k + const`` in the
        scaled states and inputs (``const`` the friction of a sliding mode)."""
        key = ("step", round(tf, 15), N, mode)
        hit = self._flows.get(key)
        if hit is None:
            plant, D = self.plant, self.D
            nu = plant.ncontrols
            Phi, Gam = self.flows(tf, N, mode)[-1]
            friction = self._friction(mode)
            const = Gam[:, nu] * friction / D if plant.frictional else np.zeros(plant.nstates)
            hit = self._flows[key] = (Phi * D[None, :] / D[:, None],
                                      Gam[:, :nu] * self.span[None, :] / D[:, None], const)
        return hit

    def _friction(self, mode):
        """The friction force of a mode on the body (``-s f_c`` sliding in sense ``s``, 0
        stuck or without friction: the clamped model has no friction input)."""
        if not self.plant.frictional or mode == STUCK:
            return 0.0
        return -mode * self.m.coulomb

    def _rows_at(self, tf, N, modes, k):
        """The rows on ``(z_k, w_k)`` at sample ``k < N``: ``[(Cz, Cw, hi, equal)]``, rows
        ``Cz z_k + Cw w_k <= hi`` (``== hi`` where ``equal``).

        Interval ``k`` of a sliding mode: the sign rows at its points, and breakaway
        where a run starts; of the stuck mode: ``|u_s| <= f_s`` at its start and points;
        the cut rows (:meth:`add_cuts`).  At the sample itself (``0 < k < N``): ``v = 0``
        where the mode changes, else the sign row of a sliding run."""
        plant, m = self.plant, self.m
        out = []
        if not plant.frictional:
            return out
        nu = plant.ncontrols
        vnorm = np.abs(plant.velocity_row * self.D).max()
        floor = self.floor / vnorm
        mode = int(modes[k])
        prev = int(modes[k - 1]) if k else None
        if k > 0:  # at the sample: v = 0 where the mode changes, else s v > eps
            row = (plant.velocity_row * self.D / vnorm)[None, :]
            if prev != mode:
                out.append((row, np.zeros((1, nu)), np.zeros(1), True))
            elif mode != STUCK:
                out.append(_upper(-mode * row, np.zeros((1, nu)), [-floor]))
        friction = self._friction(mode)
        if mode != STUCK:
            cz, cw, c0 = self._sign_rows(tf, N, mode)  # s v > eps inside the interval
            out.append(_upper(-mode * cz, -mode * cw, mode * c0 * friction - floor))
            if k == 0 or prev != mode:  # a run starts: breakaway (Eq. 11)
                rx, ru = plant.force_rows()
                fscale = max(m.static, 1e-300)
                # where no control acts on the body at once (an actuator with a lag), the
                # force on it is continuous: it breaks away as the force reaches f_s
                direct = bool(np.any(ru != 0))
                lim = -(m.static + (self.margin if direct else 0.0)) / fscale
                out.append(_upper(-mode * (rx * self.D / fscale)[None, :],
                                  -mode * (ru * self.span / fscale)[None, :], [lim]))
        else:
            cz, cw = self._stiction_rows(tf, N)  # |u_s| <= f_s over the interval
            out.append(_upper(np.vstack([cz, -cz]), np.vstack([cw, -cw]),
                              np.ones(2 * cz.shape[0])))
        cuts = self.cuts.get((N, k))
        if cuts:  # rows where a solution crossed
            fracs = tuple(sorted(cuts))
            key = ("cuts", round(tf, 15), N, mode, fracs)
            rows = self._flows.get(key)
            if rows is None:
                rows = self._flows[key] = self._dense_rows(tf, N, mode, fracs)
            cz, cw, c0 = rows
            if mode != STUCK:
                out.append(_upper(-mode * cz[0::2], -mode * cw[0::2],
                                  mode * c0[0::2] * friction - floor))
            else:
                fz, fw = cz[1::2], cw[1::2]
                out.append(_upper(np.vstack([fz, -fz]), np.vstack([fw, -fw]),
                                  np.ones(2 * len(fracs))))
        return out

    def _model(self, mode):
        """``(A, B)`` of a mode: sliding ``(A, [B, b_f])``, stuck the clamped model with a
        zero friction column, no friction ``(A, B)``."""
        plant = self.plant
        if not plant.frictional:
            return plant.A, plant.B
        if mode == STUCK:
            A, B = plant.clamped()
            return A, np.hstack([B, np.zeros((plant.nstates, 1))])
        return plant.A, np.column_stack([plant.B, plant.friction_column])

    def _point_rows(self, flows):
        """``(cz, cw, c0)`` at each ``(Phi, Gam)`` of ``flows``: the body's velocity over
        ``max |c_v D|`` (even rows: ``cz z_k + cw w_k + c0 f``, ``f`` the friction) and
        ``u_s / f_s`` (odd rows)."""
        plant, D, s, nu = self.plant, self.D, self.span, self.plant.ncontrols
        cv = plant.velocity_row
        vnorm = np.abs(cv * D).max()
        rx, ru = plant.force_rows()
        fscale = max(self.m.static, 1e-300)
        cz, cw, c0 = [], [], []
        for Phi, Gam in flows:
            cz += [(cv @ Phi) * D / vnorm, (rx @ Phi) * D / fscale]
            cw += [(cv @ Gam[:, :nu]) * s / vnorm, (rx @ Gam[:, :nu] + ru) * s / fscale]
            c0 += [cv @ Gam[:, nu] / vnorm, 0.0]
        n = plant.nstates
        return (np.array(cz).reshape(-1, n), np.array(cw).reshape(-1, nu),
                np.array(c0, float))

    def _sign_rows(self, tf, N, mode):
        """``(cz, cw, c0)``: the body's velocity at the points inside an interval of a
        sliding mode (the even rows of :meth:`_point_rows`)."""
        key = ("sign", round(tf, 15), N, mode)
        hit = self._flows.get(key)
        if hit is None:
            cz, cw, c0 = self._point_rows(self.flows(tf, N, mode)[:-1])
            hit = self._flows[key] = (cz[0::2], cw[0::2], c0[0::2])
        return hit

    def _stiction_rows(self, tf, N):
        """``(cz, cw)``: ``u_s / f_s`` at the start and the points of a stuck interval (the
        odd rows of :meth:`_point_rows`)."""
        key = ("stiction", round(tf, 15), N)
        hit = self._flows.get(key)
        if hit is None:
            n, nu = self.plant.nstates, self.plant.ncontrols
            start = [(np.eye(n), np.zeros((n, nu + 1)))]
            cz, cw, _ = self._point_rows(start + list(self.flows(tf, N, STUCK)))
            hit = self._flows[key] = (cz[1::2], cw[1::2])
        return hit

    def _dense(self, tf, N, mode):
        """:meth:`_dense_rows` at the points ``j / CUT_POINTS`` (``j = 1..CUT_POINTS-1``),
        cached: velocity rows at even, force rows at odd positions."""
        key = ("dense", round(tf, 15), N, mode)
        hit = self._flows.get(key)
        if hit is None:
            fracs = np.arange(1, CUT_POINTS) / CUT_POINTS
            hit = self._flows[key] = self._dense_rows(tf, N, mode, fracs)
        return hit

    def _dense_rows(self, tf, N, mode, fracs):
        """:meth:`_point_rows` at the fractions ``fracs`` of an interval of ``mode``."""
        return self._point_rows(zoh_flows(*self._model(mode),
                                           tf / N * np.asarray(fracs, float)))

    def add_cuts(self, tf, N, schedule, x):
        """Rows at the points of ``CUT_POINTS`` per interval where the LP's solution
        ``x`` (its variables) slides against its mode or leaves ``|u_s| <= f_s`` while
        stuck; returns the number of new cuts."""
        if not self.plant.frictional:
            return 0
        plant, nu = self.plant, self.plant.ncontrols
        modes = schedule.array()
        W = np.reshape(x, (N, nu))
        z = self._scaled_states(tf, N, modes, W)
        vnorm = np.abs(plant.velocity_row * self.D).max()
        floor = self.floor / vnorm
        new = 0
        for k in range(N):
            mode = int(modes[k])
            cz, cw, c0 = self._dense(tf, N, mode)
            friction = self._friction(mode)
            values = cz @ z[k] + cw @ W[k] + c0 * friction
            if mode != STUCK:  # the margin above the floor, row 0 of each point
                margin = mode * values[0::2] - floor
                near, limit, row = 3.0 * floor, sign_cut_limit(margin, floor), 0
            else:  # the margin below f_s, row 1
                margin = 1.0 - np.abs(values[1::2])
                near, limit, row = 1e-3, -self.tol, 1
            worst = int(np.argmin(margin))
            if margin[worst] >= near:
                continue
            # the extreme between the grid points, located on the continuous interval
            # (no nearer the interval's ends than the grid: where a run starts or stops, the
            # velocity is zero at the end itself and the floor holds from the grid inwards)
            frac = (worst + 1) / CUT_POINTS
            lo = max(frac - 1 / CUT_POINTS, 1 / CUT_POINTS)
            hi = min(frac + 1 / CUT_POINTS, 1 - 1 / CUT_POINTS)

            def gap(theta, k=k, mode=mode, friction=friction, row=row):
                a, b, c = self._dense_rows(tf, N, mode, [theta])
                value = a[row] @ z[k] + b[row] @ W[k] + c[row] * friction
                return mode * value - floor if row == 0 else 1.0 - abs(value)

            best = minimize_scalar(gap, bounds=(lo, max(hi, lo + 1e-9)), method="bounded",
                                   options={"xatol": 1e-6})
            cuts = self.cuts.setdefault((N, k), set())
            found = [(frac, margin[worst]), (float(best.x), float(best.fun))]
            if min(value for _, value in found) < limit:  # and the spread of the interval
                found += [(theta, -np.inf) for theta in SPREAD]
            for theta, value in found:
                if value < limit and round(theta, 9) not in cuts:
                    cuts.add(round(theta, 9))
                    new += 1
        return new

    def reach(self, tf, N, schedule, time_limit=None):
        """``(sigma, x)``: the smallest scaled final-state error at ``tf`` and the LP's
        variables (``(inf, None)`` where the other rows cannot hold, e.g. no breakaway).

        A reaching solution is checked between the rows' points (:meth:`add_cuts`); rows
        it violates are added and the LP solved again, up to ``MAX_CUT_ROUNDS`` times
        (cuts only remove inputs, so a ``t_f`` that does not reach stays so).
        ``time_limit`` (seconds) bounds the whole call, every round and every HiGHS
        attempt of it, and :class:`~ctrlfric._lp.budget.OutOfTime` is raised where it
        passes (one such call of a 20-mass chain had taken 113 s for a 60 s limit)."""
        deadline = None if time_limit is None else perf_counter() + time_limit
        for _ in range(MAX_CUT_ROUNDS):
            sigma, x = self._solve_once(tf, N, schedule, deadline)
            if x is None or sigma > FEASIBLE_SIGMA or not self.add_cuts(tf, N, schedule, x):
                return sigma, x
        return sigma, x

    def _solve_once(self, tf, N, schedule, deadline):
        lp = self.build(tf, N, schedule)
        self.solves += 1
        out = None
        size = lp.A_eq.shape[0] + lp.A_ub.shape[0] + lp.c.size
        # the simplex (capped), the interior point where it stalls, and the simplex without
        # presolve where both fail (HiGHS's "Solve error" on both at one t_f of a 4-mass
        # chain in a random basis, whose LP solves without presolve)
        attempts = (_highs("highs-ds", max(int(SIMPLEX_ITERATIONS_PER_SIZE * size), 1)),
                    _highs("highs-ipm"), _highs("highs-ds", presolve=False))
        for attempt in attempts:
            left = None if deadline is None else deadline - perf_counter()
            if left is not None and left <= 0:
                raise OutOfTime(f"the schedule LP at t_f = {tf:.6g} s (N = {N}) passed the "
                                "design's time limit (ctrlfric.config 'design.max_seconds'); "
                                "raise it, or try another num_samples")
            out = run_standard(attempt, lp, self.tol, time_limit=left)
            if out.status in ("optimal", "infeasible"):
                break
        if out.status == "infeasible":
            return np.inf, None
        if out.status != "optimal":
            raise SolverError(f"HiGHS failed on the schedule LP at t_f = {tf:.6g} s "
                              f"(N = {N}): {out.message}")
        return max(float(out.objective), 0.0), out.x[:-1]

    def solve(self, tf, N, schedule, time_limit=None):
        """A :class:`ScheduleSolution` at ``tf``, or None where no input reaches the target
        to the tolerance."""
        sigma, x = self.reach(tf, N, schedule, time_limit)
        if x is None or sigma > FEASIBLE_SIGMA:
            return None
        return self.solution(tf, N, schedule, x)

    def solution(self, tf, N, schedule, x):
        """Physical inputs and states of the LP's inputs ``x`` (the states propagated)."""
        plant = self.plant
        modes = schedule.array() if plant.frictional else np.ones(N, int)
        W = np.reshape(x, (N, plant.ncontrols))
        inputs = (W * self.span[None, :]).T
        states = (self._scaled_states(tf, N, modes, W) * self.D[None, :]).T
        friction = [None if (plant.frictional and md == STUCK) else self._friction(md)
                    for md in modes]
        return ScheduleSolution(float(tf), inputs, states, friction)

    def _scaled_states(self, tf, N, modes, W):
        """``z_0 .. z_N`` (rows) of the scaled inputs ``W`` (rows ``w_k``), by the steps of
        :meth:`_step`."""
        z = np.empty((N + 1, self.plant.nstates))
        z[0] = self.m.initial_state / self.D
        for k in range(N):
            Pz, Gw, const = self._step(tf, N, int(modes[k]))
            z[k + 1] = Pz @ z[k] + Gw @ W[k] + const
        return z


def sign_cut_limit(margin, floor):
    """The margin above the floor below which a sliding interval is cut: ``-floor / 2``
    (a body kept moving), ``-CREEP_DIP floor`` where the interval creeps (its velocity
    within ``CREEP_FLOORS`` floors at every point: ``margin``, the velocity less the
    floor at the interval's points, at most ``(CREEP_FLOORS - 1) floor``).

    Examples
    --------
    >>> sign_cut_limit(np.array([5.0, -2.0, 40.0]), 1.0), sign_cut_limit(np.array([500.0]), 1.0)
    (-10.0, -0.5)
    """
    if np.max(margin) <= (CREEP_FLOORS - 1.0) * floor:
        return -CREEP_DIP * floor
    return -0.5 * floor


def _merged(rows):
    """The rows of one sample in one block per kind: ``[(Cz, Cw, hi, equal)]`` with at
    most one entry for ``equal`` False and one for True."""
    out = []
    for equal in (False, True):
        part = [r for r in rows if r[3] == equal]
        if part:
            out.append((np.vstack([r[0] for r in part]), np.vstack([r[1] for r in part]),
                        np.concatenate([np.atleast_1d(r[2]) for r in part]), equal))
    return out


def _upper(Cz, Cw, hi):
    """Rows ``Cz z_k + Cw w_k <= hi`` in the form of :meth:`ScheduleLP._rows_at`."""
    return Cz, Cw, np.asarray(hi, float), False


def _condensed(steps, rows, z0, weight, target):
    """The rows of every sample written on the inputs, and the final rows.

    With ``z_{k+1} = Pz_k z_k + Gw_k w_k + const_k`` (``steps``) from ``z_0``, the state
    at sample ``k`` is ``a_k + Z_k w`` (``Z_k`` nonzero on the inputs before ``k``); each
    row ``Cz z_k + Cw w_k`` of ``rows[k]`` becomes ``(Cz Z_k) w + Cw w_k`` with its bound
    shifted by ``Cz a_k``, and the final rows are ``+-weight (z_N - target) <= sigma``
    (``sigma`` the last variable).  Returns ``(A_eq, b_eq, A_ub, b_ub)``, sparse with
    the lower-triangular pattern of a causal plant.
    """
    N, n, nu = len(steps), z0.size, steps[0][1].shape[1]
    nw = N * nu
    Z = np.zeros((n, nw))
    a = np.asarray(z0, float).copy()
    kinds = {True: _Sparse(nw + 1), False: _Sparse(nw + 1)}
    for k in range(N):
        cols = k * nu
        for Cz, Cw, hi, equal in rows[k]:
            block = np.hstack([Cz @ Z[:, :cols], Cw])
            kinds[equal].add(block, hi - Cz @ a)
        Pz, Gw, const = steps[k]
        Z[:, :cols] = Pz @ Z[:, :cols]
        Z[:, cols:cols + nu] = Gw
        a = Pz @ a + const
    F = weight[:, None] * Z
    miss = weight * (target - a)
    ones = np.ones((n, 1))
    for sign in (1.0, -1.0):
        block = np.hstack([sign * F, -ones])
        kinds[False].add(block, sign * miss)
    A_eq, b_eq = kinds[True].matrix()
    A_ub, b_ub = kinds[False].matrix()
    return A_eq, b_eq, A_ub, b_ub


class _Sparse:
    """CSR rows collected as dense blocks on the first columns (the condensed rows: those
    of sample ``k`` hold the inputs before it, and its own)."""

    def __init__(self, ncol):
        self.ncol = ncol
        self.data, self.indices, self.lengths, self.rhs = [], [], [], []

    def add(self, block, rhs):
        r, w = block.shape
        self.data.append(block.ravel())
        self.indices.append(np.tile(np.arange(w), r))
        self.lengths.append(np.full(r, w))
        self.rhs.append(np.broadcast_to(np.asarray(rhs, float), (r,)))

    def matrix(self):
        if not self.data:
            return sp.csr_matrix((0, self.ncol)), np.zeros(0)
        indptr = np.r_[0, np.cumsum(np.concatenate(self.lengths))]
        A = sp.csr_matrix((np.concatenate(self.data), np.concatenate(self.indices), indptr),
                          shape=(indptr.size - 1, self.ncol))
        A.eliminate_zeros()
        return A, np.concatenate(self.rhs)


class _Rows:
    """Sparse rows ``lo <= sum_j C_j x[col_j : col_j + width] <= hi`` collected in blocks."""

    def __init__(self, nvar):
        self.nvar = nvar
        self.r, self.c, self.v, self.lo, self.hi = [], [], [], [], []
        self.count = 0

    def add(self, blocks, lo, hi):
        lo = np.atleast_1d(np.asarray(lo, float))
        hi = np.atleast_1d(np.asarray(hi, float))
        rows = lo.size
        for col, C in blocks:
            C = np.asarray(C, float)
            if C.ndim < 2:
                C = C.reshape(rows, -1)
            ii, jj = np.nonzero(C)
            self.r.append(ii + self.count)
            self.c.append(jj + col)
            self.v.append(C[ii, jj])
        self.lo.append(lo)
        self.hi.append(hi)
        self.count += rows

    def matrix(self, nvar=None):
        nvar = self.nvar if nvar is None else nvar
        if not self.count:
            return sp.csr_matrix((0, nvar)), np.zeros(0), np.zeros(0)
        A = sp.csr_matrix((np.concatenate(self.v), (np.concatenate(self.r),
                                                    np.concatenate(self.c))),
                          shape=(self.count, nvar))
        return A, np.concatenate(self.lo), np.concatenate(self.hi)
