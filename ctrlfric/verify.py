"""Independent verification of designed inputs.

Two checks, neither of which reuses the LP's discretisation:

* :func:`propagate_zoh` advances the *continuous* model over each hold
  interval with its own matrix exponential (not :func:`control.sample_system`)
  under the LP's modelling assumption (constant friction bias);
* the nonlinear stick-slip simulator :func:`ctrlfric.simulate_friction` runs
  the equivalent input on the friction model of Eq. (2).
"""

import numpy as np
from scipy.linalg import expm

from .config import get
from .simulate import simulate_friction

__all__ = ["propagate_zoh", "verify_input"]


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


def _scaled_error(plant, error, length, tf):
    """Largest final-state error relative to L (positions) and L / t_f (velocities)."""
    return float(np.max(np.abs(error) / plant.state_scale(length, length / tf)))


def verify_input(plant, sys, friction, time, raw_inputs, equivalent_inputs,
                 initial_state, final_state, umin, umax, direction=1.0,
                 linear_rtol=None, position_rtol=None, energy_rtol=None):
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
        Acceptance thresholds (defaults ``verify.*`` of :mod:`ctrlfric.config`).

    Returns
    -------
    dict
        ``linear_error`` (largest scaled final-state error of the ZOH
        propagation of the LP input), ``bounds_violation``,
        ``min_frictional_velocity`` (sampled, in the direction of motion),
        ``nonlinear_final_state`` and ``nonlinear_final_state_error`` (the
        equivalent input through the stick-slip simulator),
        ``nonlinear_position_error`` (largest position error relative to the
        move length), ``nonlinear_backward_travel`` (distance the frictional
        body slides against the manoeuvre between samples, relative to the
        move length), ``residual_energy`` (J, None without M and K),
        ``residual_energy_ratio`` (relative to ``1/2 M_tot (L / t_f)^2``),
        ``response`` (the simulation) and ``passed``.
    """
    linear_rtol = get("verify.linear_rtol", linear_rtol)
    position_rtol = get("verify.position_rtol", position_rtol)
    energy_rtol = get("verify.energy_rtol", energy_rtol)
    x0 = np.asarray(initial_state, float)
    xf = np.asarray(final_state, float)
    tf = float(time[-1] - time[0])
    length = plant.move_length(x0, xf)
    coulomb = friction.coulomb if friction is not None else 0.0
    states = propagate_zoh(plant, time, raw_inputs, x0, bias=direction * coulomb)
    linear_error = _scaled_error(plant, states[:, -1] - xf, length, tf)
    span = max(abs(umin), abs(umax))
    violation = float(max(0.0, np.max(raw_inputs) - umax, umin - np.min(raw_inputs),
                          np.max(equivalent_inputs) - umax,
                          umin - np.min(equivalent_inputs)) / span)
    vel = states[plant.velocity_index, 1:-1] * direction
    resp = simulate_friction(sys, time, equivalent_inputs, friction, x0)
    xn = resp.final_state
    vn = direction * resp.states[plant.velocity_index]
    backward = float(np.sum(np.diff(resp.time) * np.maximum(0.0, -0.5 * (vn[1:] + vn[:-1])))
                     / length) if friction is not None else 0.0
    nl_error = xn - xf
    if plant.M is not None:
        pos_error = float(np.max(np.abs(nl_error[:plant.npositions])) / length)
        energy = plant.energy(xn, xf)
        energy_ref = 0.5 * plant.total_mass * (length / tf) ** 2
        energy_ratio = energy / energy_ref
    else:
        pos_error = _scaled_error(plant, nl_error, length, tf)
        energy, energy_ratio = None, None
    passed = bool(linear_error <= linear_rtol and violation <= 1e-6
                  and (friction is None or vel.size == 0 or vel.min() >= 0)
                  and pos_error <= position_rtol and backward <= position_rtol
                  and (energy_ratio is None or energy_ratio <= energy_rtol))
    return {
        "linear_error": linear_error,
        "bounds_violation": violation,
        "min_frictional_velocity": float(vel.min()) if vel.size else 0.0,
        "nonlinear_final_state": xn,
        "nonlinear_final_state_error": nl_error,
        "nonlinear_position_error": pos_error,
        "nonlinear_backward_travel": backward,
        "residual_energy": energy,
        "residual_energy_ratio": energy_ratio,
        "response": resp,
        "passed": passed,
        "thresholds": {"linear_rtol": linear_rtol, "position_rtol": position_rtol,
                       "energy_rtol": energy_rtol},
    }
