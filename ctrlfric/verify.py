"""Independent verification of designed inputs.

Two checks, neither of which reuses the LP's discretisation:

* :func:`propagate_zoh` advances the *continuous* model over each hold
  interval with its own matrix exponential (not :func:`control.sample_system`)
  under the LP's modelling assumption (constant friction bias);
* the nonlinear stick-slip simulator :func:`ctrlfric.simulate_friction` runs
  the equivalent input on the friction model of Eq. (2).

The frictional velocity of the propagated input is also checked between
samples (:func:`intersample_velocity`), where the LP's Eq. (10) says
nothing.  The acceptance thresholds are listed in :func:`verify_input`.
"""

import numpy as np
from scipy.linalg import expm

from .config import get
from .intersample import fastest_period, points_per_interval
from .simulate import simulate_friction

__all__ = ["propagate_zoh", "intersample_velocity", "backward_travel", "acceptance_thresholds",
           "verify_input"]


def propagate_zoh(plant, time, inputs, initial_state, bias=0.0):
    """States at the grid under piecewise-constant ``inputs - bias`` (Eq. 4).

    Parameters
    ----------
    plant : FrictionalPlant
    time : ndarray, shape (N + 1,)
    inputs : ndarray, shape (N,)
    initial_state : ndarray
    bias : float
        Constant force subtracted from the input (``f_c`` while sliding).

    Returns
    -------
    ndarray, shape (nstates, N + 1)

    Examples
    --------
    >>> import ctrlfric as cf
    >>> plant = cf.plant.frictional_plant(cf.mass_spring_chain([2.0], []))
    >>> propagate_zoh(plant, [0.0, 1.0], [3.0], [0, 0], bias=1.0)  # (3 - 1) / 2 m/s^2
    array([[0. , 0.5],
           [0. , 1. ]])
    """
    nx = plant.nstates
    aug = np.zeros((nx + 1, nx + 1))
    aug[:nx, :nx] = plant.A
    aug[:nx, nx] = plant.B
    cache = {}
    x = np.asarray(initial_state, dtype=float)
    out = [x]
    for k, dt in enumerate(np.diff(time)):
        key = round(float(dt), 15)
        if key not in cache:
            E = expm(aug * dt)
            cache[key] = (E[:nx, :nx], E[:nx, nx])
        Phi, gam = cache[key]
        x = Phi @ x + gam * (inputs[k] - bias)
        out.append(x)
    return np.column_stack(out)


def intersample_velocity(plant, time, inputs, states, bias=0.0, points=None):
    """Frictional velocity inside every hold interval, from the continuous model.

    Parameters
    ----------
    plant : FrictionalPlant
    time : ndarray, shape (N + 1,)
    inputs : ndarray, shape (N,)
    states : ndarray, shape (nstates, N + 1)
        States at the grid (for instance from :func:`propagate_zoh`).
    bias : float
        Constant force subtracted from the input.
    points : int, optional
        Points per interval (interior fractions ``j / points``); default: at
        least 16, and 16 per period of the plant's fastest mode.

    Returns
    -------
    ndarray, shape (points - 1, N)
        Velocity of the frictional body at ``t_k + j dt_k / points``.

    Examples
    --------
    >>> import numpy as np, ctrlfric as cf
    >>> plant = cf.plant.frictional_plant(cf.mass_spring_chain([1.0], []))
    >>> t, u = np.array([0.0, 1.0]), np.array([2.0])
    >>> x = propagate_zoh(plant, t, u, [0, 0])
    >>> intersample_velocity(plant, t, u, x, points=4)[:, 0]  # v = 2 tau
    array([0.5, 1. , 1.5])
    """
    nx = plant.nstates
    aug = np.zeros((nx + 1, nx + 1))
    aug[:nx, :nx] = plant.A
    aug[:nx, nx] = plant.B
    dts = np.diff(np.asarray(time, float))
    if points is None:
        points = points_per_interval(float(dts.max()), fastest_period(plant.A))
    out = np.empty((points - 1, dts.size))
    vel = plant.velocity_index
    drive = np.asarray(inputs, float) - bias
    for dt in np.unique(np.round(dts, 15)):
        cols = np.flatnonzero(np.round(dts, 15) == dt)
        for j in range(1, points):
            E = expm(aug * (dt * j / points))
            out[j - 1, cols] = E[vel, :nx] @ states[:, cols] + E[vel, nx] * drive[cols]
    return out


def _scaled_error(plant, error, length, tf):
    """Largest final-state error relative to L (positions) and L / t_f (velocities)."""
    return float(np.max(np.abs(error) / plant.state_scale(length, length / tf)))


def backward_travel(time, velocity, length):
    """Distance travelled against the manoeuvre (``velocity < 0``), relative to ``length``.

    Examples
    --------
    >>> backward_travel([0.0, 1.0, 2.0], [1.0, -1.0, -1.0], 2.0)
    0.5
    """
    v = np.asarray(velocity, float)
    return float(np.sum(np.diff(time) * np.maximum(0.0, -0.5 * (v[1:] + v[:-1]))) / length)


def acceptance_thresholds(stiction, **overrides):
    """The acceptance thresholds of a design (``verify.*`` of :mod:`ctrlfric.config`).

    Parameters
    ----------
    stiction : bool
        The design holds the frictional body stuck on some interval; its
        nonlinear final state is then judged by the ``verify.stiction_*``
        figures (see :func:`verify_input`).
    **overrides
        ``linear_rtol``, ``position_rtol``, ``energy_rtol``,
        ``backward_rtol``, ``velocity_rtol``: values that replace the
        defaults (None keeps the default).

    Returns
    -------
    dict

    Examples
    --------
    >>> acceptance_thresholds(False)["position_rtol"]
    1e-06
    >>> acceptance_thresholds(True)["position_rtol"]
    0.001
    """
    prefix = "verify.stiction_" if stiction else "verify."
    out = {
        "linear_rtol": get("verify.linear_rtol"),
        "position_rtol": get(prefix + "position_rtol"),
        "energy_rtol": get(prefix + "energy_rtol"),
        "backward_rtol": get("verify.backward_rtol"),
        "velocity_rtol": get("verify.velocity_rtol"),
    }
    out.update({k: v for k, v in overrides.items() if v is not None})
    return out


def verify_input(plant, sys, friction, time, raw_inputs, equivalent_inputs,
                 initial_state, final_state, umin, umax, direction=1.0,
                 linear_rtol=None, position_rtol=None, energy_rtol=None, stuck=None):
    """Verify a designed input; return a dict of figures and ``passed``.

    Parameters
    ----------
    plant : FrictionalPlant
    sys : control.StateSpace
        Plant handed to the nonlinear simulator.
    friction : Friction or None
    time : ndarray, shape (N + 1,)
    raw_inputs, equivalent_inputs : ndarray, shape (N,)
        LP input and the equivalent input of Eq. (15).
    initial_state, final_state : ndarray
    umin, umax : float
    direction : float
        +1 or -1: sense in which the frictional body moves (sign of the bias).
    linear_rtol, position_rtol, energy_rtol : float, optional
        Acceptance thresholds replacing those of :func:`acceptance_thresholds`.
    stuck : ndarray of bool, shape (N,), optional
        Intervals on which the design holds the body by static friction.

    Returns
    -------
    dict
        ``linear_error`` (largest scaled final-state error of the ZOH
        propagation of the LP input), ``bounds_violation``,
        ``min_frictional_velocity`` (at the samples, in the direction of
        motion, relative to ``L / t_f``), ``min_intersample_velocity`` (the
        same between samples, on the intervals where the body slides),
        ``nonlinear_final_state`` and ``nonlinear_final_state_error`` (the
        equivalent input through the stick-slip simulator),
        ``nonlinear_position_error`` (largest position error relative to the
        move length), ``nonlinear_backward_travel`` (distance the frictional
        body slides against the manoeuvre, relative to the move length),
        ``residual_energy`` (J, None without M and K),
        ``residual_energy_ratio`` (relative to ``1/2 M_tot (L / t_f)^2``),
        ``response`` (the simulation), ``thresholds``, ``failures`` (what
        missed, empty when it passed) and ``passed``.

    Notes
    -----
    The input passes when every figure is within its threshold (defaults in
    :mod:`ctrlfric.config`):

    * linear final-state error ``<= 1e-6`` (scaled by ``L`` and ``L / t_f``);
    * inputs within the bounds to ``1e-9 max|u|``;
    * with friction, the frictional velocity ``>= 0`` at the samples and
      ``>= -1e-8 L / t_f`` between them on every interval where the body
      slides (checked at 16 or more points per interval, 16 per period of
      the fastest mode), and backward travel in the stick-slip simulation
      ``<= 1e-9 L``;
    * nonlinear final position error ``<= 1e-6 L`` and residual energy
      ``<= 1e-10 (1 + w_max^2 t_f^2)`` of ``1/2 M_tot (L / t_f)^2``
      (``w_max`` the fastest natural frequency: a position error stores
      spring energy in proportion to the stiffness; measured: at most 3e-8 L
      and 2e-14 on the paper's sliding designs); for a design that holds
      the body stuck on some interval, ``<= 1e-3 L`` and ``1e-5`` in place
      of ``1e-10``.  The
      LP models a held body as creeping at ``eps`` under an input that is
      constant on each interval while the spring force changes, and that
      model error is 5e-6 to 6e-5 L on the paper's stiction designs at
      N = 400 and up to 3.5e-4 L at N = 120 (it falls as ``1 / N^2``):
      1e-6 cannot be met by a sampled design with stiction.

    Examples
    --------
    >>> import ctrlfric as cf
    >>> res = cf.design_rest_to_rest(cf.mass_spring_chain([1, 1], 1.0), [1, 1, 0, 0],
    ...                              umax=1, num_samples=60)
    >>> args = (res.plant, res.sys, None, res.time)
    >>> verify_input(*args, res.inputs, res.inputs_equivalent, res.initial_state,
    ...              res.final_state, res.umin, res.umax)["failures"]
    []
    >>> verify_input(*args, 0.99 * res.inputs, 0.99 * res.inputs_equivalent,
    ...              res.initial_state, res.final_state, res.umin, res.umax)["passed"]
    False
    """
    x0 = np.asarray(initial_state, float)
    xf = np.asarray(final_state, float)
    stiction = stuck is not None and bool(np.any(stuck))
    limits = acceptance_thresholds(stiction, linear_rtol=linear_rtol,
                                   position_rtol=position_rtol, energy_rtol=energy_rtol)
    tf = float(time[-1] - time[0])
    length = plant.move_length(x0, xf)
    coulomb = friction.coulomb if friction is not None else 0.0
    states = propagate_zoh(plant, time, raw_inputs, x0, bias=direction * coulomb)
    linear_error = _scaled_error(plant, states[:, -1] - xf, length, tf)
    span = max(abs(umin), abs(umax))
    violation = float(max(0.0, np.max(raw_inputs) - umax, umin - np.min(raw_inputs),
                          np.max(equivalent_inputs) - umax,
                          umin - np.min(equivalent_inputs)) / span)
    vscale = length / tf
    vel = states[plant.velocity_index, 1:-1] * direction / vscale
    between = np.inf
    if friction is not None:
        V = direction * intersample_velocity(plant, time, raw_inputs, states,
                                             bias=direction * coulomb) / vscale
        sliding = np.ones(V.shape[1], dtype=bool) if stuck is None else ~np.asarray(stuck)
        if sliding.any():
            between = float(V[:, sliding].min())
    resp = simulate_friction(sys, time, equivalent_inputs, friction, x0)
    xn = resp.final_state
    vn = direction * resp.states[plant.velocity_index]
    backward = backward_travel(resp.time, vn, length) if friction is not None else 0.0
    nl_error = xn - xf
    if plant.M is not None:
        pos_error = float(np.max(np.abs(nl_error[:plant.npositions])) / length)
        energy = plant.energy(xn, xf)
        energy_ref = 0.5 * plant.total_mass * (length / tf) ** 2
        energy_ratio = energy / energy_ref
    else:
        pos_error = _scaled_error(plant, nl_error, length, tf)
        energy, energy_ratio = None, None
    checks = [
        ("linear final-state error", linear_error, limits["linear_rtol"]),
        ("input bounds", violation, 1e-9),
        ("nonlinear position error", pos_error, limits["position_rtol"]),
    ]
    if friction is not None:
        checks += [
            ("negative sampled velocity", -min(vel.min(), 0.0) if vel.size else 0.0, 0.0),
            ("negative velocity between samples", -min(between, 0.0), limits["velocity_rtol"]),
            ("backward travel", backward, limits["backward_rtol"]),
        ]
    if energy_ratio is not None:
        # spring energy of a position error grows with the stiffness: the limit of the
        # ratio grows with (w_max t_f)^2, like the energy of an error at the other limits
        w2 = float(np.max(np.linalg.eigvals(np.linalg.solve(plant.M, plant.K)).real))
        checks.append(("residual energy ratio", energy_ratio,
                       limits["energy_rtol"] * (1.0 + max(w2, 0.0) * tf ** 2)))
    failures = [f"{name} {value:.2e} > {limit:.0e}" for name, value, limit in checks
                if not value <= limit]
    return {
        "linear_error": linear_error,
        "bounds_violation": violation,
        "min_frictional_velocity": float(vel.min()) if vel.size else 0.0,
        "min_intersample_velocity": between,
        "nonlinear_final_state": xn,
        "nonlinear_final_state_error": nl_error,
        "nonlinear_position_error": pos_error,
        "nonlinear_backward_travel": backward,
        "residual_energy": energy,
        "residual_energy_ratio": energy_ratio,
        "response": resp,
        "passed": not failures,
        "failures": failures,
        "stiction": stiction,
        "thresholds": limits,
    }
