"""Independent verification of a general plant's design (:mod:`ctrlfric.model.general`).

Two checks that do not reuse the design's LP:

* :func:`propagate_schedule` advances the continuous model over each hold
  interval with its own matrix exponential, in the mode the schedule says
  (sliding with friction ``-s f_c`` through its column, or clamped), and
  checks on a dense grid that the body slides the way the schedule says and
  that friction can hold it where it is stuck (``|u_s| <= f_s``);
* the stick-slip simulator (:func:`~ctrlfric.simulation.simulate.friction_response`)
  runs the input on the friction model of Eq. (2) with no schedule at all.

Thresholds are those of :func:`~ctrlfric.simulation.verify.acceptance_thresholds`
(``verify.*`` of :mod:`ctrlfric.config`): final states scaled by the
manoeuvre's basis-free state scale ``D``.
"""

from dataclasses import dataclass

import numpy as np

from ..config import get
from ..model.exponential import zoh_flows
from ..model.schedule import STUCK
from .simulate import friction_response
from .verify import acceptance_thresholds

__all__ = ["MotionVerification", "propagate_schedule", "sliding_flow", "verify_motion"]

#: points per interval of the dense sign and stiction checks
CHECK_POINTS = 64
#: the stick-slip simulation's ``rest_velocity``, relative to ``L / t_f``: a schedule
#: brings its body to rest at a sample to the LP's tolerance (3e-14 m/s on a 2-mass chain
#: at N = 400, whose body then slid on under a force between f_c and f_s, 3.2 D off its
#: target); a speed of 1e-9 L / t_f moves it by at most 1e-9 L over the whole move
REST_VELOCITY = 1e-9


@dataclass
class MotionVerification:
    """The record of a general design's verification.

    Attributes
    ----------
    passed : bool
    failures : list of str
    thresholds : dict
    linear_error : float
        Final-state error of the schedule's propagation, scaled by ``D``.
    bounds_violation : float
        Input excursion beyond the bounds, relative to the spans.
    sign_violation : float
        Largest velocity against the schedule's sense on the sliding
        intervals (dense grid), relative to ``L / t_f`` (reported).
    travel_against : float
        Distance the body travels against the schedule's sense on the sliding
        intervals, relative to ``L`` (judged by ``verify.backward_rtol``).
    stiction_excess : float
        Largest ``|u_s| / f_s - 1`` on the stuck intervals (<= 0 when friction
        holds the body).
    nonlinear_final_state : ndarray
    nonlinear_scaled_error : float
        Final-state error of the stick-slip simulation, scaled by ``D``.
    nonlinear_events : list of (float, str)
        The simulation's stick, breakaway and reversal events.
    response : FrictionResponseData
    """

    passed: bool
    failures: list
    thresholds: dict
    linear_error: float
    bounds_violation: float
    sign_violation: float
    travel_against: float
    stiction_excess: float
    nonlinear_final_state: np.ndarray
    nonlinear_scaled_error: float
    nonlinear_events: list
    response: object


def _models(plant):
    if not plant.frictional:
        return {1: (plant.A, plant.B, None)}
    sliding = (plant.A, plant.B, plant.friction_column)
    return {1: sliding, -1: sliding, STUCK: (*plant.clamped(), None)}


def sliding_flow(plant, tau):
    """``(Phi, Gamma)`` of the sliding model over ``tau``: ``x(tau) = Phi x + Gamma
    [u; f]`` with the controls ``u`` and the friction force ``f`` (``-s f_c``)."""
    return _flow(plant.A, plant.B, plant.friction_column, tau)


def _flow(A, B, bf, tau):
    return zoh_flows(A, B if bf is None else np.column_stack([B, bf]), [tau])[0]


def propagate_schedule(plant, time, inputs, modes, coulomb, initial_state, points=1):
    """States under the schedule's models at ``points`` per interval (module notes).

    Returns
    -------
    ndarray, shape (nstates, N * points + 1)
    """
    models = _models(plant)
    x = np.asarray(initial_state, float)
    out = [x]
    cache = {}
    for k, dt in enumerate(np.diff(time)):
        mode = int(modes[k]) if plant.frictional else 1
        A, B, bf = models[mode]
        key = (round(float(dt), 15), mode)
        if key not in cache:
            cache[key] = [_flow(A, B, bf, dt * j / points) for j in range(1, points + 1)]
        drive = inputs[:, k]
        if bf is not None:
            drive = np.r_[drive, -mode * coulomb]
        for Phi, Gam in cache[key]:
            out.append(Phi @ x + Gam @ drive)
        x = out[-1]
    return np.column_stack(out)


def verify_motion(manoeuvre, time, inputs, modes, refined=False):
    """Verify the input ``inputs`` (shape ``(m, N)``) with the schedule ``modes`` on the
    intervals of ``time`` (any increasing grid).

    The design passes when the propagated final state is within
    ``verify.linear_rtol`` of the target (scaled by ``D``), the inputs within
    ``verify.bounds_rtol`` of their bounds, the body travels against the
    schedule's sense by at most ``verify.backward_rtol`` of ``L``, friction
    holds it on the stuck intervals to ``1e-6`` of ``f_s``, and the
    stick-slip simulation ends within ``verify.position_rtol`` of the target
    (scaled by ``D``; ``verify.stiction_position_rtol`` where the schedule
    holds the body stuck after it has moved); the simulation takes a body slower
    than ``REST_VELOCITY L / t_f`` at a sample for one at rest there
    (``rest_velocity`` of :func:`~ctrlfric.friction_response`).  ``refined=True`` (an input with
    exact switch times, :func:`ctrlfric.refine_motion.refine_motion`) judges the
    travel by ``verify.refined_backward_rtol`` instead, and the stick-slip final
    state by ``verify.position_rtol`` even where the body sticks again.

    Returns
    -------
    MotionVerification
    """
    plant = manoeuvre.plant
    time = np.asarray(time, float)
    inputs = np.atleast_2d(np.asarray(inputs, float))
    tf = time[-1] - time[0]
    modes = np.asarray(modes, int)
    dense = propagate_schedule(plant, time, inputs, modes, manoeuvre.coulomb,
                               manoeuvre.initial_state, CHECK_POINTS)
    linear = manoeuvre.scaled_error(dense[:, -1])
    sign = stiction = -np.inf
    travel = 0.0
    restick = False
    if plant.frictional:
        v = plant.velocity_row @ dense
        speed = manoeuvre.length / tf
        fs = max(manoeuvre.static, 1e-300)
        widths = np.diff(time)
        started = False
        for k, mode in enumerate(modes):
            seg = slice(k * CHECK_POINTS, (k + 1) * CHECK_POINTS + 1)
            if mode != STUCK:
                started = True
                against = np.maximum(-mode * v[seg], 0.0)
                sign = max(sign, float(np.max(against)) / speed)
                travel += float(np.sum(0.5 * (against[1:] + against[:-1])) * widths[k]
                                / CHECK_POINTS)
            else:
                restick |= started
                u = np.repeat(inputs[:, k:k + 1], CHECK_POINTS + 1, axis=1)
                force = plant.applied_force(dense[:, seg], u)
                stiction = max(stiction, float(np.max(np.abs(force))) / fs - 1.0)
    # a refined input is solved on the stick-slip model itself: its final state is judged
    # by the sliding figures even where the body sticks again
    limits = acceptance_thresholds(restick and not refined,
                                   backward_rtol=get("verify.refined_backward_rtol")
                                   if refined else None)
    response = friction_response(plant.sys, time, inputs, manoeuvre.friction
                                 if manoeuvre.friction is not None else None,
                                 manoeuvre.initial_state,
                                 rest_velocity=REST_VELOCITY * manoeuvre.length / tf)
    final = response.final_state
    nonlinear = manoeuvre.scaled_error(final)
    bounds = manoeuvre.bounds_violation(inputs)
    checks = [("linear final state", linear, limits["linear_rtol"]),
              ("input bounds", bounds, limits["bounds_rtol"]),
              ("stick-slip final state", nonlinear, limits["position_rtol"])]
    if plant.frictional:
        checks += [("travel against the schedule", travel / manoeuvre.length,
                    limits["backward_rtol"]),
                   ("stiction force beyond f_s", max(stiction, 0.0), 1e-6)]
    failures = [f"{name} {value:.3g} > {limit:.3g}" for name, value, limit in checks
                if not value <= limit]
    return MotionVerification(
        passed=not failures, failures=failures, thresholds=limits, linear_error=linear,
        bounds_violation=bounds, sign_violation=max(sign, 0.0) if plant.frictional else 0.0,
        travel_against=travel / manoeuvre.length,
        stiction_excess=stiction if np.isfinite(stiction) else 0.0,
        nonlinear_final_state=final, nonlinear_scaled_error=nonlinear,
        nonlinear_events=list(response.events), response=response)
