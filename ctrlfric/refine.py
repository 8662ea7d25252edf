"""Exact switch times beyond the sampling grid (continuous-time refinement).

A sampled LP can only switch on its grid.  :func:`refine` keeps a design's
pulse structure (the order and levels of its bang and off segments, from
:attr:`DesignResult.pulses`) and solves for the segment durations in
continuous time:

``'newton'``
    Designs whose frictional body never sticks: the plant with the constant
    friction bias is linear, so the final state is an exact function of the
    switch times (matrix exponentials) with an analytic Jacobian
    ``d x(t_f) / d t_i = e^{A (t_f - t_i)} B (a_i - a_{i+1})``.  Newton's
    method on the final-state conditions (and the sensitivity conditions of a
    desensitized design) converges quadratically; the result is the true
    continuous minimum for that structure, never later than the LP's ``t_f``.
``'shooting'``
    Designs with stiction or positive pulses: the durations are adjusted so
    that the nonlinear stick-slip simulation itself ends at rest at the target
    and the frictional body never travels backwards (least squares on
    :func:`ctrlfric.simulate_friction`, with the backward travel as one more
    residual), within the LP's final time.  A compensation segment holds the
    stuck body with the force that cancels its spring force; it starts where
    the simulated body comes to rest and ends once static friction can hold
    the body with a margin of ``HOLD_MARGIN``.

Every refined profile is verified: the amplitudes stay the design's levels
(so the bounds hold), and the refined input is run through the stick-slip
simulator on a dense grid (at least 2000 points besides the switch times):
the frictional velocity is checked between switches, not only at samples,
and the final error and residual energy are reported.
"""

import numpy as np
from scipy.linalg import expm
from scipy.optimize import OptimizeResult, least_squares

from .exceptions import CtrlfricError
from .pulses import BANG, COMPENSATION, OFF, TRANSITION, PulseSequence
from .result import DesignResult
from .simulate import simulate_friction

__all__ = ["refine", "RefinedDesign"]


class RefinedDesign(OptimizeResult):
    """Result of :func:`refine`.

    Attributes
    ----------
    success : bool
        The refined input passed its verification.
    method : str
        ``'newton'`` or ``'shooting'``.
    pulses : PulseSequence
        The refined input.
    tf : float
        Refined final time.
    switch_times : ndarray
        Interior switch times (between segments).
    residual : float
        Largest final-state error of the refined input in the stick-slip
        simulation, relative to the move length (positions) and length / t_f
        (velocities).
    model_residual : float
        Residual of the equations that were solved (linear model or shooting).
    residual_energy : float or None
        Energy left at ``t_f`` in the stick-slip simulation (J).
    min_frictional_velocity : float
        Smallest frictional velocity on the dense grid (direction of motion).
    backward_travel : float
        Distance the frictional body travels against the manoeuvre, relative
        to the move length (at most 1e-6 for a successful refinement; a
        sliding design refined by Newton must keep a positive velocity).
    iterations : int
    response : FrictionResponseData
    design : DesignResult
        The sampled design that was refined.

    Examples
    --------
    >>> import ctrlfric as cf
    >>> res = cf.design_rest_to_rest(cf.mass_spring_chain([1, 1], 1.0), [1, 1, 0, 0],
    ...                              umax=1, num_samples=40)
    >>> ref = res.refine()
    >>> ref.success, ref.method, ref.tf <= res.tf
    (True, 'newton', True)
    """

    def plot(self, ax=None):
        """Draw the refined and the sampled equivalent input; return the figure."""
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots()
        d = self.design
        ax.step(d.time, np.r_[d.inputs_equivalent, d.inputs_equivalent[-1]], where="post",
                color="0.6", label=f"sampled, t_f = {d.tf:.6f} s")
        self.pulses.plot(ax=ax, color="C0", label=f"refined, t_f = {self.tf:.6f} s")
        ax.legend()
        return ax.figure

    def __repr__(self):
        return (f"RefinedDesign(success={self.success}, method={self.method!r}, "
                f"tf={self.tf:.9g}, residual={self.residual:.2e})")


def _structure(result):
    """The design's segments as (kind, levels, piece fractions, duration).

    Bang segments get the exact bound they sit at; a compensation segment
    keeps its sampled pieces, described by their fractions of its duration.
    """
    span = max(abs(result.umax), abs(result.umin))
    bp = result.pulses.breakpoints
    out = []
    for start, end, kind, values in result.pulses.segments():
        if kind == BANG:
            mean = float(np.mean(values))
            level = result.umax if mean > 0.5 * (result.umax + result.umin) else result.umin
            if abs(mean - level) > 1e-3 * span:
                level = mean
            levels, frac = np.array([level]), np.array([1.0])
        elif kind in (OFF, TRANSITION):  # a transition sliver is the sampled stop instant
            kind = OFF
            levels, frac = np.array([0.0]), np.array([1.0])
        else:
            levels = np.asarray(values, float)
            edges = np.r_[start, bp[(bp > start) & (bp < end)], end]
            frac = np.diff(edges) / (end - start)
        out.append((kind, levels, frac, end - start))
    return out


def _sequence(structure, durations):
    """PulseSequence for the structure with segment ``durations``."""
    bps, amps, kinds = [0.0], [], []
    for (kind, levels, frac, _), dur in zip(structure, durations, strict=True):
        t0 = bps[-1]
        if dur <= 0:
            continue
        edges = t0 + dur * np.cumsum(frac)
        for e, a in zip(edges, levels, strict=True):
            if e > bps[-1]:
                bps.append(float(e))
                amps.append(float(a))
                kinds.append(kind)
    return PulseSequence(bps, amps, kinds)


def _scale(result, plant_scale_tf):
    plant = result.plant
    L = plant.move_length(result.initial_state, result.final_state)
    return L, plant.state_scale(L, L / plant_scale_tf)


def _newton(result, structure, max_iter, tol):
    """Newton on the linear biased model (with sensitivity states if any)."""
    if result.get("sensitivity") is not None:
        aug = result.sensitivity
        plant = aug.plant
        x0 = aug.extend(result.direction * result.initial_state)
        xf = aug.extend(result.direction * result.final_state)
        rows = np.setdiff1d(np.arange(plant.nstates), aug.free_final)
        L = result.plant.move_length(result.initial_state, result.final_state)
        scale = aug.state_scale(L, L / result.tf)
    else:
        plant = result.plant
        x0 = result.direction * result.initial_state
        xf = result.direction * result.final_state
        rows = np.arange(plant.nstates)
        L, scale = _scale(result, result.tf)
    A, B = plant.A, plant.B
    nx = A.shape[0]
    bias = result.friction.coulomb if result.friction is not None else 0.0
    levels = np.array([result.direction * s[1][0] for s in structure]) - bias
    d = np.array([s[3] for s in structure], dtype=float)
    aug_m = np.zeros((nx + 1, nx + 1))
    aug_m[:nx, :nx] = A
    aug_m[:nx, nx] = B

    def final_and_jacobian(d):
        x = x0.copy()
        ends = []
        for dur, a in zip(d, levels, strict=True):
            E = expm(aug_m * dur)
            x = E[:nx, :nx] @ x + E[:nx, nx] * a
            ends.append(x)
        tf = d.sum()
        bounds = np.cumsum(d)
        Jb = np.empty((nx, d.size))
        for i in range(d.size - 1):  # boundary i between segment i and i+1
            Jb[:, i] = expm(A * (tf - bounds[i])) @ B * (levels[i] - levels[i + 1])
        Jb[:, -1] = A @ x + B * levels[-1]  # moving t_f (end of last segment)
        # durations: b_i = sum_{k<=i} d_k, so dx/dd_k = sum_{i>=k} dx/db_i
        Jd = np.cumsum(Jb[:, ::-1], axis=1)[:, ::-1]
        return x, Jd

    it = 0
    for it in range(1, max_iter + 1):
        x, J = final_and_jacobian(d)
        r = ((x - xf) / scale)[rows]
        if np.max(np.abs(r)) < tol:
            break
        Js = (J / scale[:, None])[rows]
        step = np.linalg.lstsq(Js, -r, rcond=None)[0]
        # damp steps that would make a duration negative
        shrink = 1.0
        neg = step < 0
        if np.any(neg):
            shrink = min(1.0, 0.9 * np.min(d[neg] / -step[neg]))
        d = d + shrink * step
    x, _ = final_and_jacobian(d)
    return d, float(np.max(np.abs(((x - xf) / scale)[rows]))), it


#: a compensation segment ends only when the spring force is this far inside the
#: stiction band (the paper, Section 3: switching off near the bound risks motion)
HOLD_MARGIN = 1e-3


def _hold_forces(plant, x_start, edges):
    """Mean input over each piece that holds the stuck body (cancels its spring force).

    While the body is stuck the rest of the plant evolves as ``x' = A0 x``
    (its velocity row zeroed) whatever the input, so the force to cancel is
    known: ``u = -A[vel] x(t) / gain``, averaged over each piece.
    """
    vel = plant.velocity_index
    A0 = plant.A.copy()
    A0[vel] = 0.0
    nx = A0.shape[0]
    aug = np.zeros((2 * nx, 2 * nx))
    aug[:nx, :nx] = A0
    aug[:nx, nx:] = np.eye(nx)
    row = plant.A[vel] / plant.input_gain
    out = []
    for t0, t1 in zip(edges[:-1], edges[1:], strict=True):
        E0, E1 = expm(aug * (t0 - edges[0])), expm(aug * (t1 - edges[0]))
        integral = (E1[:nx, nx:] - E0[:nx, nx:]) @ x_start
        out.append(-row @ integral / (t1 - t0))
    return np.array(out)


def _simulate_structure(result, structure, durations, hold=True):
    """Simulate the structure; compensation pieces hold the body (see _hold_forces).

    Returns the PulseSequence actually applied and the simulation.
    """
    sys, fr, plant = result.sys, result.friction, result.plant
    x = np.asarray(result.initial_state, float)
    t0 = 0.0
    bps, amps, kinds = [0.0], [], []
    times, states, modes, events = [], [], [], []

    def run(edges, values):
        nonlocal x
        sim = simulate_friction(sys, edges - edges[0], values, fr, x)
        times.append(edges[0] + sim.time)
        states.append(sim.states)
        modes.append(sim.mode)
        events.extend((edges[0] + t, k) for t, k in sim.events)
        x = sim.final_state

    pending_e, pending_a = [0.0], []
    for (kind, levels, frac, _), dur in zip(structure, durations, strict=True):
        if dur <= 0:
            continue
        edges = t0 + dur * np.r_[0.0, np.cumsum(frac)]
        if kind == COMPENSATION:
            if pending_a:
                run(np.asarray(pending_e), np.asarray(pending_a))
            values = _hold_forces(plant, x, edges) if hold else np.asarray(levels, float)
            run(edges, values)
            pending_e, pending_a = [edges[-1]], []
        else:
            values = np.asarray(levels, float)
            pending_e.append(edges[-1])
            pending_a.append(values[0])
        for e, a in zip(edges[1:], values, strict=True):
            bps.append(float(e))
            amps.append(float(a))
            kinds.append(kind)
        t0 = edges[-1]
    if pending_a:
        run(np.asarray(pending_e), np.asarray(pending_a))
    seq = PulseSequence(bps, amps, kinds)
    return seq, (np.concatenate(times), np.hstack(states), events, x)


def _align_compensation(result, structure, durations):
    """Start every compensation segment where the body actually comes to rest.

    The LP reaches its velocity floor on a sample; the stick-slip body stops
    somewhat earlier or later.  Holding it from the true instant is what the
    LP's compensation means, and it starts the shooting next to a solution.
    """
    d = durations.copy()
    for k, seg in enumerate(structure):
        if seg[0] != COMPENSATION or k == 0 or structure[k - 1][0] == COMPENSATION:
            continue
        start_prev = float(np.sum(d[:k - 1]))
        trial = d[:k].copy()
        trial[-1] *= 2.0  # let the previous segment run on until the body stops
        _, (_, _, events, _) = _simulate_structure(result, structure[:k], trial)
        stops = [t for t, kind in events if kind in ("stick", "reversal") and t > start_prev]
        if stops:
            d[k - 1] = stops[0] - start_prev
        # hold until static friction alone can take over with a margin, then switch off
        if result.friction is not None and k + 1 < len(structure):
            _, (_, _, _, x_hold) = _simulate_structure(result, structure[:k], d[:k])
            start = float(np.sum(d[:k]))
            grid = start + np.linspace(0.0, 3.0 * d[k], 601)
            force = np.abs(_hold_forces(result.plant, x_hold, grid))
            limit = (1.0 - HOLD_MARGIN) * result.friction.static
            beyond = np.flatnonzero(force > limit)
            if beyond.size and beyond[-1] + 1 < force.size:
                new_end = grid[beyond[-1] + 1]
                grow = new_end - (start + d[k])
                if grow > 0 and d[k + 1] > grow:
                    d[k] += grow
                    d[k + 1] -= grow
    return d


def _shoot(result, structure, max_iter, tol, *, hold, align, keep_tf):
    """Least squares on the nonlinear simulation's final state and backward travel.

    ``hold``: compensation pieces hold the stuck body (else the LP's values,
    stretched with their segment); ``align``: start from
    :func:`_align_compensation`; ``keep_tf``: the input may not end later
    than the sampled design.
    """
    L, scale = _scale(result, result.tf)
    d0 = np.array([s[3] for s in structure], dtype=float)
    if align:
        d0 = _align_compensation(result, structure, d0)
    vel = result.plant.velocity_index
    T = result.tf

    def full(x):
        return np.r_[x, T - np.sum(x)] if keep_tf else np.asarray(x, float)

    calls = [0]

    def residual(x):
        calls[0] += 1
        d = full(x)
        late = max(0.0, -d[-1]) / T
        d[-1] = max(d[-1], 0.0)
        _, (t, X, _, xf) = _simulate_structure(result, structure, d, hold)
        # distance travelled backwards: zero unless the body reverses (it must not)
        v = result.direction * X[vel]
        back = np.sum(np.diff(t) * np.maximum(0.0, -0.5 * (v[1:] + v[:-1]))) / L
        r = np.r_[(xf - result.final_state) / scale, back, late]
        if np.max(np.abs(r)) < max(tol, SHOOTING_TOL):
            raise _Converged(x, r)
        return r

    x0 = d0[:-1] if keep_tf else d0
    try:
        sol = least_squares(residual, x0, bounds=(0.0, np.inf), method="trf",
                            x_scale=x0 + 1e-12, xtol=1e-15, ftol=1e-15, gtol=1e-15,
                            max_nfev=max_iter * (d0.size + 1), diff_step=1e-7)
        x, r = sol.x, sol.fun
    except _Converged as done:
        x, r = done.x, done.r
    d = full(x)
    d[-1] = max(d[-1], 0.0)
    return d, float(np.max(np.abs(r))), calls[0]


class _Converged(Exception):
    """Raised inside the residual once the target is met (least_squares has no callback)."""

    def __init__(self, x, r):
        super().__init__()
        self.x, self.r = np.array(x, dtype=float), r


#: shooting stops once the scaled final error and backward travel are below this
SHOOTING_TOL = 1e-9

#: shooting strategies, tried in order until one verifies
SHOOTING_STRATEGIES = (
    {"hold": False, "align": False, "keep_tf": True},
    {"hold": False, "align": False, "keep_tf": False},
    {"hold": True, "align": True, "keep_tf": True},
    {"hold": True, "align": True, "keep_tf": False},
)


def refine(result, method="auto", *, max_iter=50, tol=1e-12, dense_points=2000):
    """Exact (continuous-time) switch times for a design's pulse structure.

    Parameters
    ----------
    result : DesignResult
        A design from :func:`ctrlfric.design_rest_to_rest` (not range-robust).
    method : {'auto', 'newton', 'shooting'}
        ``'auto'``: Newton when the design never sticks, shooting otherwise.
    max_iter : int
        Newton iterations (shooting: function evaluations per unknown).
    tol : float
        Target residual of the solved equations (scaled final state).
    dense_points : int
        Size of the uniform grid added to the switch times for the dense
        check of the refined input.

    Returns
    -------
    RefinedDesign

    Raises
    ------
    CtrlfricError
        Unknown method, a range-robust design, or an input without segments.

    Notes
    -----
    Newton solves as many conditions as the structure has durations; when
    there are more durations than conditions the least-norm Newton step is
    taken (the durations nearest the LP's).  The shooting method moves the
    pieces of a compensation segment with its ends (stretching them).  For a
    desensitized design, Newton also zeroes the sensitivity states; shooting
    matches only the physical final state.  Shooting tries, in order, the
    strategies of ``SHOOTING_STRATEGIES`` until one verifies: the LP's
    compensation values stretched with their segment, or a compensation that
    applies the force holding the stuck body (computed from the simulated
    state) and starts where the simulated body stops; each first with the
    final time kept at most the LP's, then with it free.  The reported
    ``strategy`` says which one was used.

    Examples
    --------
    >>> import ctrlfric as cf
    >>> sys = cf.mass_spring_chain([1, 1], 1.0)
    >>> res = cf.design_rest_to_rest(sys, [1, 1, 0, 0], umax=1, num_samples=100)
    >>> ref = cf.refine(res)
    >>> [round(float(t), 5) for t in ref.switch_times], round(ref.tf, 5)
    ([1.00268, 2.10893, 3.21519], 4.21787)
    """
    if not isinstance(result, DesignResult):
        raise CtrlfricError(f"refine needs a DesignResult from cf.design_rest_to_rest, got "
                            f"{type(result).__name__}")
    if result.get("robust") is not None:
        raise CtrlfricError("refine works on regular and desensitized designs; a range-robust "
                            "design's box conditions have no exact switch-time equations")
    if method not in ("auto", "newton", "shooting"):
        raise CtrlfricError(f"method must be 'auto', 'newton' or 'shooting', got {method!r}")
    structure = _structure(result)
    if not structure:
        raise CtrlfricError("the design has no pulse segments to refine")
    has_comp = any(s[0] == COMPENSATION for s in structure)
    if method == "auto":
        method = "shooting" if (result.stuck.any() or has_comp) else "newton"
    if method == "newton" and has_comp:
        raise CtrlfricError("Newton refinement needs bang and off segments only; "
                            "use method='shooting' for designs with compensation")
    if method == "newton":
        durations, model_residual, iterations = _newton(result, structure, max_iter, tol)
        return _verify(result, method, _sequence(structure, durations), model_residual,
                       iterations, dense_points, {})
    best = None
    for strategy in SHOOTING_STRATEGIES:
        durations, model_residual, iterations = _shoot(result, structure, max_iter, tol,
                                                       **strategy)
        seq, _ = _simulate_structure(result, structure, durations, strategy["hold"])
        out = _verify(result, method, seq, model_residual, iterations, dense_points, strategy)
        if out.success:
            return out
        if best is None or out.residual + out.backward_travel < best.residual + \
                best.backward_travel:
            best = out
    return best


def _verify(result, method, seq, model_residual, iterations, dense_points, strategy):
    """Dense stick-slip check of a refined sequence; build the RefinedDesign."""
    # verification on a dense grid by the stick-slip simulator
    grid = np.union1d(seq.breakpoints, np.linspace(0.0, seq.tf, dense_points))
    u = seq(grid[:-1] + 0.5 * np.diff(grid))
    sim = simulate_friction(result.sys, grid, u, result.friction, result.initial_state)
    tf = seq.tf
    if method == "shooting" and seq.kinds[-1] == OFF:
        # the input ends with an off segment: t_f is when the plant comes to rest
        last_pulse_end = seq.breakpoints[np.flatnonzero(np.asarray(seq.amplitudes) != 0)[-1] + 1]
        sticks = [t for t, k in sim.events if k == "stick" and t >= last_pulse_end - 1e-12]
        if sticks:
            tf = float(max(sticks[-1], last_pulse_end))
            if tf < seq.tf:
                seq = PulseSequence(np.r_[seq.breakpoints[seq.breakpoints < tf], tf],
                                    seq.amplitudes[: np.sum(seq.breakpoints < tf)],
                                    seq.kinds[: np.sum(seq.breakpoints < tf)])
    L, scale = _scale(result, tf)
    err = (sim.final_state - result.final_state) / scale
    vel = result.direction * sim.states[result.plant.velocity_index]
    energy = (result.plant.energy(sim.final_state, result.final_state)
              if result.plant.M is not None else None)
    span = max(abs(result.umin), abs(result.umax))
    in_bounds = bool(np.all(seq.amplitudes <= result.umax + 1e-9 * span)
                     and np.all(seq.amplitudes >= result.umin - 1e-9 * span))
    residual = float(np.max(np.abs(err)))
    inside = (sim.time > 0) & (sim.time < tf)
    backward = float(np.sum(np.diff(sim.time) * np.maximum(0.0, -0.5 * (vel[1:] + vel[:-1])))
                     / L) if result.friction is not None else 0.0
    success = bool(in_bounds and residual < 1e-6 and backward < 1e-6
                   and (result.friction is None or method == "shooting"
                        or vel[inside].min() > 0))
    return RefinedDesign(
        success=success, method=method, pulses=seq, tf=tf, switch_times=seq.switch_times,
        residual=residual, model_residual=model_residual, residual_energy=energy,
        backward_travel=backward, strategy=strategy,
        min_frictional_velocity=float(vel.min()), iterations=iterations, response=sim,
        design=result, message="refined input verified" if success else
        "refined input failed its verification")
