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

Variables are scaled (states by the ``variable_scale`` of
:class:`~ctrlfric.model.motion.GeneralManoeuvre`, controls by their spans; the
final state's error ``sigma`` in its accuracy scale ``D``, ``state_scale``),
rows by their largest coefficient, and the LP is solved by HiGHS's dual simplex
with absolute tolerance ``tol`` (1e-9 by default; the interior point where the
simplex stalls past ``SIMPLEX_ITERATIONS_PER_SIZE``).  Each row holds to ``tol``
whatever the size of the move.  The final-state rows are written on the inputs, so
the input's own final state meets ``sigma`` to that and to the accuracy of the
flows (:func:`ctrlfric.model.exponential.zoh_flows`: 3e-8 of ``D`` on a stiff
2-mass chain in a random basis at N = 45; written through the state variables it
had been 2.4e-6 on a 5-mass one).  What a user gets is the verification's figure,
:func:`ctrlfric.simulation.verify_motion.verify_motion`'s propagation of the input
within ``verify.linear_rtol`` (1e-6 of ``D``).
"""

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.optimize import minimize_scalar

from ..exceptions import SolverError
from ..model.exponential import zoh_flows
from ..model.intersample import MAX_POINTS, POINTS_PER_PERIOD, fastest_period
from ..model.schedule import STUCK
from .backends.highs import solve_standard
from .backends.standard_form import LinearProgram, run_standard

__all__ = ["ScheduleLP", "ScheduleSolution", "FEASIBLE_SIGMA"]

#: a final-state error (scaled by D) up to this counts as reaching the target
FEASIBLE_SIGMA = 1e-9
#: fewest points per interval of the sign and stiction rows
MIN_ROW_POINTS = 2
#: points per interval at which a solution is checked for cuts
CUT_POINTS = 64
#: rounds of cuts at one t_f
MAX_CUT_ROUNDS = 12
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
        """The ``ctrlfric._lp.backends.standard_form.LinearProgram`` (variables
        ``[w_0, z_1, w_1, z_2, ..., w_{N-1}, z_N]``)."""
        m, plant = self.m, self.plant
        n, nu = plant.nstates, plant.ncontrols
        D, s = self.D, self.span
        modes = schedule.array() if plant.frictional else np.ones(N, int)
        stride = nu + n
        nvar = N * stride
        w_at = lambda k: k * stride  # noqa: E731
        z_at = lambda k: (k - 1) * stride + nu  # noqa: E731  (k >= 1)
        eq, ub = _Rows(nvar), _Rows(nvar)
        z0 = m.initial_state / D
        if plant.frictional:
            cv_z = plant.velocity_row * D
            vnorm = np.abs(cv_z).max()
            rx, ru = plant.force_rows()
            fscale = max(m.static, 1e-300)
            rx_z, ru_w = rx * D / fscale, ru * s / fscale
            # where no control acts on the body at once (an actuator with a lag), the force
            # on it is continuous: it breaks away as the force reaches f_s (no margin)
            direct = bool(np.any(ru != 0))
        steps = []
        for k in range(N):
            mode = int(modes[k])
            flows = self.flows(tf, N, mode)
            Phi, Gam = flows[-1]
            friction = 0.0 if (not plant.frictional or mode == STUCK) else -mode * m.coulomb
            Pz = Phi * D[None, :] / D[:, None]
            Gw = Gam[:, :nu] * s[None, :] / D[:, None]
            const = (Gam[:, nu] * friction / D) if plant.frictional else np.zeros(n)
            steps.append((Pz, Gw, const))
            # z_{k+1} - Pz z_k - Gw w_k = const
            cols = [(z_at(k + 1), np.eye(n)), (w_at(k), -Gw)]
            rhs = const.copy()
            if k == 0:
                rhs += Pz @ z0
            else:
                cols.append((z_at(k), -Pz))
            eq.add(cols, rhs, rhs)
            if not plant.frictional:
                continue
            prev = int(modes[k - 1]) if k else None
            zk = None if k == 0 else z_at(k)
            if mode != STUCK:
                cz, cw, c0 = self._sign_rows(tf, N, mode)  # s v > eps inside the interval
                self._point(ub, zk, z0, w_at(k), -mode * cz, -mode * cw,
                            mode * c0 * friction - self.floor / vnorm)
                if k == 0 or prev != mode:  # a run starts: breakaway (Eq. 11)
                    lim = -(m.static + (self.margin if direct else 0.0)) / fscale
                    self._point(ub, zk, z0, w_at(k), -mode * rx_z[None, :],
                                -mode * ru_w[None, :], [lim])
            else:
                cz, cw = self._stiction_rows(tf, N)  # |u_s| <= f_s over the interval
                ones = np.ones(cz.shape[0])
                self._point(ub, zk, z0, w_at(k), np.vstack([cz, -cz]), np.vstack([cw, -cw]),
                            np.r_[ones, ones])
            cuts = self.cuts.get((N, k))
            if cuts:  # rows where a solution crossed
                fracs = tuple(sorted(cuts))
                key = ("cuts", round(tf, 15), N, mode, fracs)
                rows = self._flows.get(key)
                if rows is None:
                    rows = self._flows[key] = self._dense_rows(tf, N, mode, fracs)
                cz, cw, c0 = rows
                if mode != STUCK:
                    self._point(ub, zk, z0, w_at(k), -mode * cz[0::2], -mode * cw[0::2],
                                mode * c0[0::2] * friction - self.floor / vnorm)
                else:
                    fz, fw = cz[1::2], cw[1::2]
                    self._point(ub, zk, z0, w_at(k), np.vstack([fz, -fz]),
                                np.vstack([fw, -fw]), np.ones(2 * len(fracs)))
            if k + 1 < N:  # at the next sample: v = 0 where the mode changes, else s v > eps
                row = cv_z / vnorm
                if int(modes[k + 1]) != mode:
                    eq.add([(z_at(k + 1), row[None, :])], [0.0], [0.0])
                elif mode != STUCK:
                    ub.add([(z_at(k + 1), -mode * row[None, :])], [-np.inf],
                           [-self.floor / vnorm])
        lb = np.empty(nvar)
        up = np.empty(nvar)
        for k in range(N):
            lb[w_at(k):w_at(k) + nu] = m.umin / s
            up[w_at(k):w_at(k) + nu] = m.umax / s
            lb[z_at(k + 1):z_at(k + 1) + n] = -np.inf
            up[z_at(k + 1):z_at(k + 1) + n] = np.inf
        # the final state within sigma of its target, sigma minimised (the reach measure:
        # 0 where t_f is feasible, and HiGHS always has a feasible LP to answer on), written
        # on the inputs themselves (z_N = M z_0 + sum_k G_k w_k + c): through the state
        # variables it would add up the N state equations' residuals
        sigma = nvar
        gains, offset = _final_map(steps, z0)
        weight = self.final_weight[:, None]
        target = self.final_weight * (m.final_state / D - offset)
        for sign in (1.0, -1.0):
            ub.add([(w_at(k), sign * weight * G) for k, G in enumerate(gains)]
                   + [(sigma, -np.ones((n, 1)))], np.full(n, -np.inf), sign * target)
        A_eq, lo_eq, _ = eq.matrix(nvar + 1)
        A_ub, _, hi_ub = ub.matrix(nvar + 1)
        c = np.zeros(nvar + 1)
        c[sigma] = 1.0
        return LinearProgram(c=c, A_eq=A_eq, b_eq=lo_eq, A_ub=A_ub, b_ub=hi_ub,
                             lb=np.r_[lb, 0.0], ub=np.r_[up, np.inf])

    def _point(self, rows, zk, z0, wk, cz, cw, limit):
        """``cz z_k + cw w_k <= limit`` row by row (``z_0`` substituted at ``k = 0``)."""
        rhs = np.asarray(limit, float).copy()
        cols = [(wk, cw)]
        if zk is None:
            rhs -= cz @ z0
        else:
            cols.append((zk, cz))
        rows.add(cols, np.full(rhs.size, -np.inf), rhs)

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
        plant, nu, n = self.plant, self.plant.ncontrols, self.plant.nstates
        X = np.reshape(x, (N, nu + n))
        z = np.vstack([self.m.initial_state / self.D, X[:, nu:]])
        modes = schedule.array()
        vnorm = np.abs(plant.velocity_row * self.D).max()
        floor = self.floor / vnorm
        new = 0
        for k in range(N):
            mode = int(modes[k])
            cz, cw, c0 = self._dense(tf, N, mode)
            friction = 0.0 if mode == STUCK else -mode * self.m.coulomb
            values = cz @ z[k] + cw @ X[k, :nu] + c0 * friction
            if mode != STUCK:  # the margin above the floor, row 0 of each point
                margin = mode * values[0::2] - floor
                near, limit, row = 3.0 * floor, -0.5 * floor, 0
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
                value = a[row] @ z[k] + b[row] @ X[k, :nu] + c[row] * friction
                return mode * value - floor if row == 0 else 1.0 - abs(value)

            best = minimize_scalar(gap, bounds=(lo, max(hi, lo + 1e-9)), method="bounded",
                                   options={"xatol": 1e-6})
            cuts = self.cuts.setdefault((N, k), set())
            for theta, value in ((frac, margin[worst]), (float(best.x), float(best.fun))):
                if value < limit and round(theta, 9) not in cuts:
                    cuts.add(round(theta, 9))
                    new += 1
        return new

    def reach(self, tf, N, schedule, time_limit=None):
        """``(sigma, x)``: the smallest scaled final-state error at ``tf`` and the LP's
        variables (``(inf, None)`` where the other rows cannot hold, e.g. no breakaway).

        A reaching solution is checked between the rows' points (:meth:`add_cuts`); rows
        it violates are added and the LP solved again, up to ``MAX_CUT_ROUNDS`` times
        (cuts only remove inputs, so a ``t_f`` that does not reach stays so)."""
        for _ in range(MAX_CUT_ROUNDS):
            sigma, x = self._solve_once(tf, N, schedule, time_limit)
            if x is None or sigma > FEASIBLE_SIGMA or not self.add_cuts(tf, N, schedule, x):
                return sigma, x
        return sigma, x

    def _solve_once(self, tf, N, schedule, time_limit):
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
            out = run_standard(attempt, lp, self.tol, time_limit=time_limit)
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
        """Physical inputs and states of the LP's variables ``x``."""
        plant, m = self.plant, self.m
        n, nu = plant.nstates, plant.ncontrols
        stride = nu + n
        X = np.reshape(x, (N, stride))
        inputs = (X[:, :nu] * self.span[None, :]).T
        states = np.column_stack([m.initial_state, (X[:, nu:] * self.D[None, :]).T])
        modes = schedule.array() if plant.frictional else np.ones(N, int)
        friction = [None if (plant.frictional and md == STUCK)
                    else (-md * m.coulomb if plant.frictional else 0.0) for md in modes]
        return ScheduleSolution(float(tf), inputs, states, friction)


def _final_map(steps, z0):
    """``([G_k], c)`` with ``z_N = sum_k G_k w_k + c`` for the scaled state equations
    ``z_{k+1} = Pz_k z_k + Gw_k w_k + const_k`` in ``steps`` from ``z_0``."""
    n = z0.size
    M = np.eye(n)
    gains = [None] * len(steps)
    offset = np.zeros(n)
    for k in range(len(steps) - 1, -1, -1):
        Pz, Gw, const = steps[k]
        gains[k] = M @ Gw
        offset += M @ const
        M = M @ Pz
    return gains, offset + M @ z0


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
