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
    residual).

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
from .pulses import BANG, COMPENSATION, OFF, PulseSequence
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
    """Segments with exact levels: list of (kind, level or piece values, piece fractions)."""
    segs = []
    for start, end, kind, values in result.pulses.segments():
        if kind == BANG:
            level = result.umax if np.mean(values) > 0.5 * (result.umax + result.umin) \
                else result.umin
            if abs(np.mean(values) - level) > 1e-3 * max(abs(result.umax), abs(result.umin)):
                level = float(np.mean(values))
            segs.append((kind, np.array([level]), np.array([1.0])))
        elif kind == OFF:
            segs.append((kind, np.array([0.0]), np.array([1.0])))
        else:
            pieces = [p for p in range(len(result.pulses.kinds))]
            del pieces
            segs.append((kind, np.asarray(values, float), None))
        segs[-1] = segs[-1] + (start, end)
    # piece fractions of compensation segments, from the sampled breakpoints
    bp = result.pulses.breakpoints
    out = []
    for kind, levels, frac, start, end in segs:
        if kind == COMPENSATION:
            inside = bp[(bp > start) & (bp < end)]
            edges = np.r_[start, inside, end]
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


def _shoot(result, structure, max_iter, tol):
    """Least squares on the nonlinear simulation's final state."""
    sys = result.sys
    L, scale = _scale(result, result.tf)
    d0 = np.array([s[3] for s in structure], dtype=float)

    vel = result.plant.velocity_index

    def residual(d):
        seq = _sequence(structure, d)
        sim = simulate_friction(sys, seq.breakpoints, seq.amplitudes, result.friction,
                                result.initial_state)
        # distance travelled backwards: zero unless the body reverses (it must not)
        v = result.direction * sim.states[vel]
        back = np.sum(np.diff(sim.time) * np.maximum(0.0, -0.5 * (v[1:] + v[:-1]))) / L
        return np.r_[(sim.final_state - result.final_state) / scale, back]

    sol = least_squares(residual, d0, bounds=(0.0, np.inf), method="trf", x_scale=d0 + 1e-12,
                        xtol=1e-15, ftol=1e-15, gtol=1e-15, max_nfev=max_iter * (d0.size + 1),
                        diff_step=1e-7)
    return sol.x, float(np.max(np.abs(sol.fun))), int(sol.nfev)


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
    matches only the physical final state.

    Examples
    --------
    >>> import ctrlfric as cf
    >>> sys = cf.mass_spring_chain([1, 1], 1.0)
    >>> res = cf.design_rest_to_rest(sys, [1, 1, 0, 0], umax=1, num_samples=100)
    >>> ref = cf.refine(res)
    >>> [round(float(t), 5) for t in ref.switch_times], round(ref.tf, 5)
    ([1.00268, 2.10893, 3.21519], 4.21787)
    """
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
    else:
        durations, model_residual, iterations = _shoot(result, structure, max_iter, tol)
    seq = _sequence(structure, durations)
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
        backward_travel=backward,
        min_frictional_velocity=float(vel.min()), iterations=iterations, response=sim,
        design=result, message="refined input verified" if success else
        "refined input failed its verification")
