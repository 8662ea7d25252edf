"""Independent references for the property suite.

Nothing here uses ctrlfric's LP, verification or plant analysis: the chain
matrices are built from the masses and springs, the input is propagated with
this module's own matrix exponentials, and the reference LP is the paper's
dense (condensed, Eqs. 7 and 12) program solved by ``scipy.optimize.linprog``
(HiGHS), with the velocity also kept positive at points between the samples.
Only the nonlinear check uses ctrlfric's ``simulate_friction``, with the
independent ``method='ivp'`` integrator (solve_ivp, DOP853).
"""

from dataclasses import dataclass, replace

import control as ct
import numpy as np
from scipy.linalg import expm
from scipy.optimize import linprog

import ctrlfric as cf


@dataclass
class Case:
    """One random manoeuvre."""

    masses: list
    springs: list
    dampers: list
    actuated: int
    distance: float
    umax: float
    static: float
    coulomb: float
    positive: bool
    desensitize: str | None
    num_samples: int

    @property
    def friction(self):
        return cf.Friction(self.static, self.coulomb) if self.coulomb > 0 else None

    def sys(self):
        return cf.mass_spring_chain(self.masses, self.springs if len(self.masses) > 1 else [],
                                    self.dampers if len(self.masses) > 1 else 0.0,
                                    actuated=self.actuated)


def chain_matrices(case):
    """``A``, ``B`` of the chain with states ``[x; v]``, built from its parameters."""
    m = np.asarray(case.masses, float)
    n = m.size
    K = np.zeros((n, n))
    C = np.zeros((n, n))
    for i in range(n - 1):
        for mat, val in ((K, case.springs[i]), (C, case.dampers[i])):
            mat[i, i] += val
            mat[i + 1, i + 1] += val
            mat[i, i + 1] -= val
            mat[i + 1, i] -= val
    A = np.zeros((2 * n, 2 * n))
    A[:n, n:] = np.eye(n)
    A[n:, :n] = -K / m[:, None]
    A[n:, n:] = -C / m[:, None]
    B = np.zeros(2 * n)
    B[n + case.actuated] = 1.0 / m[case.actuated]
    return A, B


def _zoh(A, B, dt):
    n = A.shape[0]
    M = np.zeros((n + 1, n + 1))
    M[:n, :n], M[:n, n] = A, B
    E = expm(M * dt)
    return E[:n, :n], E[:n, n]


def _condensed(A, B, dt, N, fc):
    """States after k steps as ``S[k] @ u + s[k]`` (from rest, bias ``-fc`` every step)."""
    Ad, Bd = _zoh(A, B, dt)
    n = A.shape[0]
    S = np.zeros((N + 1, n, N))
    s = np.zeros((N + 1, n))
    for k in range(N):
        S[k + 1] = Ad @ S[k]
        S[k + 1][:, k] += Bd
        s[k + 1] = Ad @ s[k] - Bd * fc
    return S, s


def propagate(A, B, time, u, bias):
    """States at the grid from rest at 0 under ``u - bias`` held on each interval."""
    x = np.zeros(A.shape[0])
    out = [x]
    for k, dt in enumerate(np.diff(time)):
        Ad, Bd = _zoh(A, B, dt)
        x = Ad @ x + Bd * (u[k] - bias)
        out.append(x)
    return np.column_stack(out)


def velocity_between(A, B, time, u, states, bias, vel, points=8):
    """Velocity of state ``vel`` at ``points - 1`` interior points of every interval."""
    dts = np.diff(time)
    out = np.empty((points - 1, dts.size))
    for k, dt in enumerate(dts):
        for j in range(1, points):
            Ad, Bd = _zoh(A, B, dt * j / points)
            out[j - 1, k] = Ad[vel] @ states[:, k] + Bd[vel] * (u[k] - bias)
    return out


def _fine_points(A, dt, floor=8):
    """Interior points per interval: 32 per period of the fastest mode, at least ``floor``."""
    w = np.abs(np.linalg.eigvals(A)).max()
    return int(min(512, max(floor, np.ceil(32 * w * dt / (2 * np.pi)))))


class Undecided(Exception):
    """The reference LP hit its time limit: it neither found an input nor ruled one out."""


def reference_feasible(case, tf, points=8, tol=1e-9, rounds=12, bounds=(), time_limit=None,
                       floor=None):
    """Does the dense LP at ``tf`` have an input that reaches the target?

    Constraints (positive direction, mirrored as ctrlfric does): final state
    (Eq. 7) and, for ``desensitize='k'``, its derivative in ``log k``
    (central differences), frictional velocity ``>= eps`` at samples 2..N (Eq. 10) and
    ``>= 0`` at ``points - 1`` points inside every interval, breakaway
    (Eq. 11), bounds (Eq. 13 or 16).  Rows are scaled by the move length and
    ``L / t_f``.  The velocity of the answer is then checked on a fine grid
    (32 points per period of the fastest mode); every interior point where it
    is below ``-1e-8 L / t_f`` becomes another row and the LP is solved again
    (at most ``rounds`` times), so an input is returned only when it keeps the
    body moving forward in continuous time.  ``bounds``: ``(c, lower, upper)``
    on ``c . x`` (positive direction) held the same way, at the samples and
    between them.  ``floor``: the velocity floor ``eps`` at the samples in m/s
    (default ``1e-6 L / t_f``).  Returns the input or None; raises
    :class:`Undecided` when HiGHS stops at ``time_limit`` seconds.
    """
    options = {"primal_feasibility_tolerance": tol}
    if time_limit is not None:
        options["time_limit"] = time_limit
    A, B = chain_matrices(case)
    n = len(case.masses)
    N = case.num_samples
    L = abs(case.distance)
    vel = n + case.actuated
    fc = case.coulomb
    lo = 0.0 if case.positive else -case.umax
    hi = case.umax
    dt = tf / N
    S, s = _condensed(A, B, dt, N, fc)
    scale = np.r_[np.full(n, L), np.full(n, L / tf)]
    target = np.r_[np.full(n, L), np.zeros(n)]
    A_eq = S[N] / scale[:, None]
    b_eq = (target - s[N]) / scale
    if case.desensitize == "k":  # d x(t_f) / d log k = 0, by central differences in log k
        h = 1e-4
        ends = []
        for f in (1 + h, 1 - h):
            scaled = Case(**{**case.__dict__, "springs": [f * k for k in case.springs]})
            Sf, sf = _condensed(*chain_matrices(scaled), dt, N, fc)
            ends.append((Sf[N], sf[N]))
        dS = (ends[0][0] - ends[1][0]) / (2 * h)
        ds = (ends[0][1] - ends[1][1]) / (2 * h)
        A_eq = np.vstack([A_eq, dS / scale[:, None]])
        b_eq = np.r_[b_eq, -ds / scale]
    box = [(lo, hi)] * N
    unit = np.zeros(2 * n)
    unit[vel] = 1.0
    # every output kept: (coefficients, lower, upper, row scale); the velocity >= 0 between
    # samples (>= eps at them) with friction, and the user's bounds everywhere
    outputs = [(unit, 0.0, np.inf, L / tf)] if case.friction is not None else []
    outputs += [(np.asarray(c, float), lo_, hi_, float(np.max(np.abs(c * scale))))
                for c, lo_, hi_ in bounds]
    if not outputs:
        res = linprog(np.zeros(N), A_eq=A_eq, b_eq=b_eq, bounds=box, method="highs",
                      options=options)
        if res.status == 1:
            raise Undecided
        return res.x if res.status == 0 else None
    if case.friction is not None:
        box[0] = (max(lo, case.static * (1 + 1e-6)), hi)
    rows, rhs = [], []

    def keep(c, lo_, hi_, r, row, const, floor=0.0):  # lo_ + floor <= row @ u + const <= hi_
        if np.isfinite(lo_):
            rows.append(-row / r)
            rhs.append((const - lo_ - floor) / r)
        if np.isfinite(hi_):
            rows.append(row / r)
            rhs.append((hi_ - const) / r)

    def interior(c, frac, k):  # c . x(t_k + frac dt) is row @ u + const
        Aj, Bj = _zoh(A, B, dt * frac)
        row = c @ Aj @ S[k]
        row[k] += c @ Bj
        return row, c @ Aj @ s[k] - (c @ Bj) * fc

    for c, lo_, hi_, r in outputs:
        at_samples = (1e-6 * L / tf if floor is None else floor) if c is unit else 0.0
        for k in range(1, N):  # at the samples
            keep(c, lo_, hi_, r, c @ S[k], c @ s[k], at_samples)
        for j in range(1, points):
            for k in range(N):
                keep(c, lo_, hi_, r, *interior(c, j / points, k))
    fine = _fine_points(A, dt)
    fracs = np.arange(1, fine) / fine
    flows = [_zoh(A, B, dt * f) for f in fracs]
    for _ in range(rounds):
        res = linprog(np.zeros(N), A_ub=np.array(rows), b_ub=np.array(rhs), A_eq=A_eq,
                      b_eq=b_eq, bounds=box, method="highs", options=options)
        if res.status == 1:
            raise Undecided
        if res.status != 0:
            return None
        u = res.x
        x = np.einsum("kij,j->ki", S[:N], u) + s[:N]  # states at the samples
        added = 0
        for f, (Aj, Bj) in zip(fracs, flows, strict=True):
            for c, lo_, hi_, r in outputs:
                y = x @ (c @ Aj) + (c @ Bj) * (u - fc)
                for k in np.flatnonzero((y < lo_ - 1e-8 * r) | (y > hi_ + 1e-8 * r)):
                    keep(c, lo_, hi_, r, *interior(c, f, k))
                    added += 1
        if not added:
            return u
    return None


def check_success(case, res):
    """Reasons why a returned success is wrong (empty list: it is right)."""
    A, B = chain_matrices(case)
    n = len(case.masses)
    L = abs(case.distance)
    sign = np.sign(case.distance)
    fr = case.friction
    bias = sign * fr.coulomb if fr is not None else 0.0
    x = propagate(A, B, res.time, res.inputs, bias)
    wrong = _linear_wrong(case, x[:, -1], res.tf)
    wrong += _bounds_wrong(case, res.inputs, res.inputs_equivalent)
    if fr is None:
        return wrong
    vel = n + case.actuated
    V = sign * velocity_between(A, B, res.time, res.inputs, x, bias, vel) / (L / res.tf)
    if np.any(sign * x[vel, 1:-1] < 0):
        wrong.append("negative velocity at a sample")
    sliding = ~np.asarray(res.stuck)
    if sliding.any() and V[:, sliding].min() < -1e-8:
        wrong.append(f"sliding backwards between samples ({V[:, sliding].min():.2e} L/t_f)")
    sim = cf.simulate_friction(res.sys, res.time, res.inputs_equivalent, fr, method="ivp")
    return wrong + _stick_slip_wrong(case, sim, res.stuck.any())


def _linear_wrong(case, final, tf):
    """``['linear final state']`` where ``final`` misses the rigid translation by more
    than 1e-6 (positions by ``L``, velocities by ``L / t_f``), else ``[]``."""
    n = len(case.masses)
    L = abs(case.distance)
    target = np.r_[np.full(n, case.distance), np.zeros(n)]
    scale = np.r_[np.full(n, L), np.full(n, L / tf)]
    return ["linear final state"] if np.max(np.abs(final - target) / scale) > 1e-6 else []


def _bounds_wrong(case, *inputs):
    """``['input bounds']`` where any of ``inputs`` leaves the case's bounds (1e-9 of
    ``umax``), else ``[]``."""
    sign = np.sign(case.distance)
    lo = 0.0 if case.positive else -case.umax
    for u in inputs:
        if np.max(sign * u) > case.umax * (1 + 1e-9) or np.min(sign * u) < lo - 1e-9 * case.umax:
            return ["input bounds"]
    return []


def _stick_slip_wrong(case, sim, stuck):
    """What a stick-slip simulation ``sim`` of the case's chain misses: final positions
    beyond 1e-6 L (1e-3 L where the body sticks), backward travel beyond 1e-6 L (the
    stated tolerance: that of the position)."""
    n = len(case.masses)
    L = abs(case.distance)
    wrong = []
    miss = np.max(np.abs(sim.final_state[:n] - case.distance)) / L
    if miss > (1e-3 if stuck else 1e-6):
        wrong.append(f"nonlinear final position {miss:.2e} L")
    v = np.sign(case.distance) * sim.states[n + case.actuated]
    back = np.sum(np.diff(sim.time) * np.maximum(0.0, -0.5 * (v[1:] + v[:-1]))) / L
    if back > 1e-6:
        wrong.append(f"backward travel {back:.2e} L")
    return wrong


def refusal_is_false(case, guess, probes=8, time_limit=None):
    """A refusal is false when the reference LP is feasible at some probed ``t_f``.

    Returns that ``t_f``, None (infeasible at every probe), or ``'undecided'``
    when a probe hit ``time_limit`` and none was feasible.
    """
    undecided = False
    for tf in guess * np.geomspace(1.0, 50.0, probes):
        try:
            if reference_feasible(case, tf, time_limit=time_limit) is not None:
                return float(tf)
        except Undecided:
            undecided = True
    return "undecided" if undecided else None


#: a certified design's lower end is refuted when the reference LP is feasible this much
#: (relative) below it: ten times the search's tolerance (1e-7), with the reference
#: given the design's own velocity floor
CERTIFICATE_MARGIN = 1e-6


def refutes_certificate(case, res, margin=CERTIFICATE_MARGIN, time_limit=None):
    """A certified design's lower end ``tf_lower``, tested as a lower bound.

    The reference LP has no breakaway row but the first (Eq. 11) and keeps the
    velocity in continuous time: every input that keeps the body moving forward, and
    every one that creeps at the floor, meets it; so no design can be certified above
    its minimum.  Returns the ``t_f`` at ``(1 - margin) tf_lower`` where the reference
    finds an input, else None (also when undecided).
    """
    if not res.tf_certified or case.friction is None:
        return None
    tf = (1 - margin) * res.tf_lower
    try:
        u = reference_feasible(case, tf, time_limit=time_limit, floor=res.velocity_epsilon)
    except Undecided:
        return None
    return None if u is None else float(tf)


def rigid_time(case):
    """Rigid-body time of the move (a lower bound of the minimum time)."""
    M = sum(case.masses)
    accel = case.umax - case.coulomb
    decel = case.coulomb + (0.0 if case.positive else case.umax)
    return float(np.sqrt(2 * abs(case.distance) * M * (1 / accel + 1 / decel)))


def classify(case, minimal=False):
    """Run ctrlfric on ``case``: ('verified' | 'wrong' | 'not minimal' | 'refused' | 'crash',
    detail, result); ``minimal`` also tests a certified design's lower end
    (:func:`refutes_certificate`)."""
    import warnings

    sys = case.sys()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            res = cf.design_rest_to_rest(sys, cf.rigid_translation(sys, case.distance),
                                         umax=case.umax, friction=case.friction,
                                         positive=case.positive, num_samples=case.num_samples,
                                         desensitize=case.desensitize)
        except (cf.InfeasibleError, cf.SolverError, cf.VerificationError) as err:
            return "refused", str(err), None
        except Exception as err:  # noqa: BLE001 - any other exception is a crash
            return "crash", f"{type(err).__name__}: {err}", None
    if not res.success:
        return "unverified", res.message, res
    wrong = check_success(case, res)
    if wrong:
        return "wrong", "; ".join(wrong), res
    faster = refutes_certificate(case, res) if minimal else None
    if faster is not None:
        return ("not minimal", f"certified t_f = {res.tf:.8g} s (lower end "
                f"{res.tf_lower:.8g} s), but the reference LP is feasible at {faster:.8g} s",
                res)
    return "verified", "", res


def random_basis(n, seed):
    """A well-conditioned random change of basis ``z = T x`` (condition number below 50)."""
    rng = np.random.default_rng(seed)
    while True:
        T = rng.normal(size=(n, n))
        if np.linalg.cond(T) < 50:
            return T


def in_random_basis(case, seed):
    """The case's chain in a random basis, read as a general plant: ``(sys, T, friction)``.

    With friction, the force on the pushed mass is a second input column ``Ff``
    (the pushed mass's column of ``B``) and that mass's velocity an output
    ``body``, so that both survive the change of basis ``z = T x``.
    """
    return chain_in_random_basis(case.sys(), case.friction, case.actuated, seed)


def chain_in_random_basis(chain, friction, actuated, seed):
    """``(sys, T, friction)``: ``chain`` in the random basis ``z = T x`` of ``seed``, its
    friction (a :class:`ctrlfric.Friction` or None) on mass ``actuated`` named by a
    velocity output ``body`` and a friction input ``Ff`` (see :func:`in_random_basis`)."""
    nx = chain.nstates
    A, B = np.asarray(chain.A, float), np.asarray(chain.B, float)
    if friction is None:
        sys, named = ct.ss(A, B, np.eye(nx), 0), None
    else:
        C = np.vstack([np.eye(nx), np.eye(nx)[nx // 2 + actuated]])
        sys = ct.ss(A, np.column_stack([B, B]), C, 0, inputs=["u", "Ff"],
                    outputs=[f"y{i}" for i in range(nx)] + ["body"])
        named = cf.Friction(friction.static, friction.coulomb, velocity="body", input="Ff")
    T = random_basis(nx, seed)
    return ct.similarity_transform(sys, T), T, named


def check_success_in_basis(case, res):
    """Reasons why a design of ``case`` in another basis is wrong, judged in the chain's
    own coordinates: the input bounds, and the chain's response to the design's control
    (the ZOH propagation without friction; the stick-slip simulation, method 'ivp', with
    it: final positions within 1e-6 L, 1e-3 L where the body sticks, no backward travel
    beyond 1e-6 L)."""
    u = np.asarray(res.inputs, float)[0]
    wrong = _bounds_wrong(case, u)
    if case.friction is None:
        A, B = chain_matrices(case)
        return wrong + _linear_wrong(case, propagate(A, B, res.time, u, 0.0)[:, -1], res.tf)
    sim = cf.simulate_friction(case.sys(), res.time, u, case.friction, method="ivp")
    return wrong + _stick_slip_wrong(case, sim, bool(res.stuck_intervals))


def classify_in_basis(case, seed):
    """:func:`classify` of ``case`` designed in a random basis (:func:`in_random_basis`) by
    the general path (``cf.design_motion``, forward motion), without desensitizing (the
    general path has no sensitivity states); no certificate test (the general path
    certifies per schedule).  Returns ``(outcome, detail, result, case)`` with the case as
    designed."""
    import warnings

    case = replace(case, desensitize=None)
    sys, T, friction = in_random_basis(case, seed)
    x = np.r_[np.full(len(case.masses), case.distance), np.zeros(len(case.masses))]
    low, high = (0.0, case.umax) if case.positive else (-case.umax, case.umax)
    if case.distance < 0:
        low, high = -high, -low
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            res = cf.design_motion(sys, T @ x, umax=high, umin=low, friction=friction,
                                   num_samples=case.num_samples)
        except (cf.InfeasibleError, cf.SolverError, cf.VerificationError) as err:
            return "refused", str(err), None, case
        except Exception as err:  # noqa: BLE001 - any other exception is a crash
            return "crash", f"{type(err).__name__}: {err}", None, case
    if not res.success:
        return "unverified", res.message, res, case
    wrong = check_success_in_basis(case, res)
    if wrong:
        return "wrong", "; ".join(wrong), res, case
    return "verified", "", res, case
