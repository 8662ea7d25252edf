"""The sampled problem with the body's motion free: a sign per interval as binaries (MILP).

The paper notes that motion of both signs needs mixed-integer programming.
Here every interval ``k`` has two binaries, ``p_k`` (sliding forward) and
``n_k`` (sliding backward), stuck when both are 0, and the friction force
``f_k`` is a variable of the interval:

* ``f_k = -f_c`` where ``p_k``, ``+f_c`` where ``n_k``, and ``|f_k| <= f_s``
  (the force that holds the body) where it is stuck, with ``v = 0`` at both
  ends of a stuck interval;
* the sign rows, the velocity floor inside runs, the breakaway where a run
  starts and the stiction rows of ``ctrlfric._lp.schedule``, each switched
  on by its binaries through big-M bounds that are proved for the sampled
  model (the L1 norm of its impulse responses under the bounded inputs and
  friction force).

One model (the free plant driven by the controls and ``f_k``) holds on every
interval, so the MILP's stuck intervals hold the body at the samples and
with a constant friction force between them: the sampled relaxation of the
clamped model.  Its minimum over ``t_f`` is the global minimum of that
sampled problem over every schedule; the schedule it finds is then polished
by the exact schedule LP (``ctrlfric._lp.schedule``).
"""

import time

import numpy as np
from scipy.optimize import Bounds, LinearConstraint, milp

from ..exceptions import SolverError
from ..model.exponential import zoh_flows
from ..model.schedule import BACKWARD, FORWARD, MotionSchedule
from .schedule import _Rows

__all__ = ["SignMILP"]

#: points per interval at which the MILP's sign rows hold (the schedule LP that polishes
#: its schedule holds them at the points that resolve the fastest mode)
MILP_POINTS = 4
#: binaries are read as 1 above this value
BINARY_HALF = 0.5


class SignMILP:
    """The MILP of one manoeuvre at given ``(t_f, N)``; see the module notes.

    Parameters
    ----------
    lp : ScheduleLP
        The schedule LP of the manoeuvre (its scales, floor and margin are used).
    """

    def __init__(self, lp):
        self.lp = lp
        self.solves = 0
        self.seconds = 0.0

    def _bigM(self, Phi, Gam, rows, N, z0):
        """Proved bounds of ``|row . z_k|`` over ``k <= N`` (sampled model, bounded inputs)."""
        lp = self.lp
        lo = np.r_[lp.m.umin / lp.span, -1.0]
        hi = np.r_[lp.m.umax / lp.span, 1.0]
        size = np.maximum(np.abs(lo), np.abs(hi))
        out = []
        for row in rows:
            r = row.copy()
            free = abs(r @ z0)
            total, worst = 0.0, free
            for _ in range(N):
                total += np.abs(r @ Gam) @ size
                r = r @ Phi
                worst = max(worst, abs(r @ z0) + total)
            out.append(1.5 * worst + 1.0)
        return out

    def solve(self, tf, N, time_limit):
        """A :class:`~ctrlfric.model.schedule.MotionSchedule` that reaches the target at
        ``tf``, ``None`` where none does (proved), or ``'timeout'``."""
        lp, m, plant = self.lp, self.lp.m, self.lp.plant
        n, nu = plant.nstates, plant.ncontrols
        D, s = lp.D, lp.span
        fs = max(m.static, 1e-300)
        dt = tf / N
        P = min(len(lp.flows(tf, N, FORWARD)), MILP_POINTS)
        taus = dt * np.arange(1, P + 1) / P
        flows = zoh_flows(plant.A, np.column_stack([plant.B, plant.friction_column]), taus)
        Phi, Gam = flows[-1]
        Pz = Phi * D[None, :] / D[:, None]
        G = np.column_stack([Gam[:, :nu] * s[None, :], Gam[:, nu] * fs]) / D[:, None]
        cv = plant.velocity_row * D
        vnorm = np.abs(cv).max()
        rx, ru = plant.force_rows()
        rxz, ruw = rx * D / fs, ru * s / fs
        direct = bool(np.any(ru != 0))
        z0 = m.initial_state / D
        Mv, Mf = self._bigM(Pz, G, [cv / vnorm, rxz], N, z0)
        Mf += np.abs(ruw).sum()
        floor = lp.floor / vnorm
        # variables per interval: w (nu), f (1), p, n, z_{k+1} (n)
        stride = nu + 3 + n
        nvar = N * stride
        W = lambda k: k * stride  # noqa: E731
        F = lambda k: k * stride + nu  # noqa: E731
        Pv = lambda k: k * stride + nu + 1  # noqa: E731
        Nv = lambda k: k * stride + nu + 2  # noqa: E731
        Z = lambda k: (k - 1) * stride + nu + 3  # noqa: E731
        eq, ub = _Rows(nvar), _Rows(nvar)
        inf = np.inf
        fc = m.coulomb / fs
        brk = 1.0 + (lp.margin / fs if direct else 0.0)

        def state(k):  # the column of z_k, None for the fixed z_0
            return None if k == 0 else Z(k)

        def row(blocks, const, hi):  # sum(blocks) + const <= hi, z_0 terms folded in
            cols, rhs = [], hi - const
            for col, c in blocks:
                if col is None:
                    rhs -= float(np.asarray(c) @ z0)
                else:
                    cols.append((col, np.atleast_2d(c)))
            ub.add(cols, [-inf], [rhs])

        for k in range(N):
            cols = [(Z(k + 1), np.eye(n)), (W(k), -G[:, :nu]), (F(k), -G[:, nu:])]
            rhs = np.zeros(n)
            if k == 0:
                rhs = Pz @ z0
            else:
                cols.append((Z(k), -Pz))
            eq.add(cols, rhs, rhs)
            # friction per mode
            for b, target in ((Pv(k), -fc), (Nv(k), fc)):
                ub.add([(F(k), [[1.0]]), (b, [[2.0]])], [-inf], [target + 2.0])
                ub.add([(F(k), [[-1.0]]), (b, [[2.0]])], [-inf], [-target + 2.0])
            ub.add([(Pv(k), [[1.0]]), (Nv(k), [[1.0]])], [-inf], [1.0])
            # velocity: signs at the points of the interval (its end included), the floor
            # inside it
            for j, (Phi_j, Gam_j) in enumerate(flows):
                cz = (plant.velocity_row @ Phi_j) * D / vnorm
                cw = (plant.velocity_row @ Gam_j[:, :nu]) * s / vnorm
                cf = (plant.velocity_row @ Gam_j[:, nu]) * fs / vnorm
                lift = floor if j < len(flows) - 1 else 0.0
                row([(state(k), -cz), (W(k), -cw), (F(k), [-cf]), (Pv(k), [Mv])], 0.0,
                    Mv - lift)
                row([(state(k), cz), (W(k), cw), (F(k), [cf]), (Nv(k), [Mv])], 0.0,
                    Mv - lift)
            # stuck: v = 0 at both ends
            for kk in (k, k + 1):
                if kk in (0, N):
                    continue
                for sign in (1.0, -1.0):
                    ub.add([(Z(kk), sign * np.atleast_2d(cv / vnorm)), (Pv(k), [[-Mv]]),
                            (Nv(k), [[-Mv]])], [-inf], [0.0])
            # the floor at a sample inside a run
            if k >= 1:
                ub.add([(Z(k), -np.atleast_2d(cv / vnorm)), (Pv(k - 1), [[Mv]]),
                        (Pv(k), [[Mv]])], [-inf], [2 * Mv - floor])
                ub.add([(Z(k), np.atleast_2d(cv / vnorm)), (Nv(k - 1), [[Mv]]),
                        (Nv(k), [[Mv]])], [-inf], [2 * Mv - floor])
            # breakaway where a run starts (p_{-1} = n_{-1} = 0 at rest)
            for sign, b in ((1.0, Pv), (-1.0, Nv)):
                blocks = [(state(k), -sign * rxz), (W(k), -sign * ruw), (b(k), [Mf])]
                if k >= 1:
                    blocks.append((b(k - 1), [-Mf]))
                row(blocks, 0.0, -brk + Mf)
            # stiction at the start and the end of a stuck interval
            for sign in (1.0, -1.0):
                row([(state(k), sign * rxz), (W(k), sign * ruw), (Pv(k), [-Mf]),
                     (Nv(k), [-Mf])], 0.0, 1.0)
                cz_end = rxz @ Pz
                cw_end = rxz @ G[:, :nu] + ruw
                cf_end = rxz @ G[:, nu]
                row([(state(k), sign * cz_end), (W(k), sign * cw_end), (F(k), [sign * cf_end]),
                     (Pv(k), [-Mf]), (Nv(k), [-Mf])], 0.0, 1.0)
        zf = m.final_state / D
        eq.add([(Z(N), np.eye(n))], zf, zf)
        lb = np.full(nvar, -np.inf)
        up = np.full(nvar, np.inf)
        integrality = np.zeros(nvar)
        for k in range(N):
            lb[W(k):W(k) + nu] = m.umin / s
            up[W(k):W(k) + nu] = m.umax / s
            lb[F(k)], up[F(k)] = -1.0, 1.0
            for b in (Pv(k), Nv(k)):
                lb[b], up[b], integrality[b] = 0.0, 1.0, 1
        A_eq, lo_eq, hi_eq = eq.matrix()
        A_ub, lo_ub, hi_ub = ub.matrix()
        started = time.perf_counter()
        res = milp(np.zeros(nvar), integrality=integrality, bounds=Bounds(lb, up),
                   constraints=[LinearConstraint(A_eq, lo_eq, hi_eq),
                                LinearConstraint(A_ub, lo_ub, hi_ub)],
                   options={"time_limit": max(float(time_limit), 0.5), "presolve": True})
        self.seconds += time.perf_counter() - started
        self.solves += 1
        if res.status == 2:
            return None
        if res.status == 0 and res.x is not None:
            X = res.x
            modes = [FORWARD if X[Pv(k)] > BINARY_HALF else
                     BACKWARD if X[Nv(k)] > BINARY_HALF else 0 for k in range(N)]
            return MotionSchedule(modes)
        if res.status == 1:
            return "timeout"
        raise SolverError(f"HiGHS's MILP failed at t_f = {tf:.6g} s (N = {N}): {res.message}")
