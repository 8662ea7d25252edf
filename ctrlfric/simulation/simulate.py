"""Nonlinear stick-slip simulation of the frictional plant (paper Eqs. 2-3).

The friction on the frictional body follows Eq. (2) as written:

* sliding (``v != 0``): Coulomb friction ``f_c sgn(v)``;
* stuck (``v = 0``) while the other forces ``u_s`` (Eq. 3) stay within
  ``|u_s| <= f_s``: friction balances them and the body stays at rest;
* breakaway when ``|u_s|`` exceeds ``f_s``: sliding starts in the direction of
  ``u_s``.  Velocity reversals are allowed.

Each mode is linear and the input is piecewise constant, so between events the
state is advanced exactly with matrix exponentials of the *continuous* model
(``method='exact'``, the default).  Events (the velocity reaching zero, the
stuck body's force reaching ``f_s``) are located by a sign test on sub-steps of
at most a sixteenth of the shortest natural period, then by Brent's method to
machine precision.  ``method='ivp'`` integrates the same hybrid model with
:func:`scipy.integrate.solve_ivp` (DOP853 with event functions) as an
independent check.  No smoothing (``tanh``) is used.  Where modes end as
soon as they start, again and again (a body at rest with a force of ``f_s``
to within rounding, as when ``f_s = f_c``), one sub-step is taken without
events: sliding in the sense of the force where the body keeps moving that
way over it, stuck otherwise.
"""

import contextlib
import threading
from dataclasses import dataclass
from time import perf_counter

import control as ct
import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from ..config import get
from ..exceptions import CtrlfricError, VerificationError
from ..model.exponential import zoh_flows
from ..model.friction import Friction
from ..model.general import general_plant
from ..model.plant import frictional_plant
from ..validation import finite_array, finite_scalar, keyword_alias, state_vector

__all__ = ["friction_response", "simulate_friction", "FrictionResponseData", "STUCK",
           "SLIDING_POSITIVE", "SLIDING_NEGATIVE"]

STUCK, SLIDING_POSITIVE, SLIDING_NEGATIVE = 0, 1, -1
#: a mode that ends within this fraction of a sub-step (or of its grid interval, if
#: shorter) is a rounding step: ZENO_RUN of them in a row (or three that end at once) are
#: the stick-slip boundary, crossed by one sub-step without events (_boundary_step)
ZENO_FRACTION = 1e-9
ZENO_RUN = 20
#: there, a force within this fraction of f_s is on the boundary: a slide is tried
BOUNDARY_RTOL = 1e-9


class FrictionResponseData(ct.TimeResponseData):
    """:class:`control.TimeResponseData` with the stick/slip trace.

    Attributes
    ----------
    mode : ndarray of int
        At each time point: ``0`` stuck, ``+1`` sliding forward, ``-1``
        sliding backward (after an event the new mode is recorded).
    events : list of (float, str)
        Times and kinds (``'stick'``, ``'breakaway'``, ``'reversal'``) of the
        mode changes.
    final_state : ndarray
        State at the last time point.

    Examples
    --------
    >>> import ctrlfric as cf
    >>> resp = cf.simulate_friction(cf.mass_spring_chain([1.0], []), [0, 1], [1.0],
    ...                             cf.Friction(1.5, 1.0))
    >>> resp.mode.tolist(), resp.stuck_time
    ([0, 0], 1.0)
    """

    def __init__(self, *args, mode=None, events=None, **kwargs):
        super().__init__(*args, **kwargs)
        self.mode = mode
        self.events = events or []
        self.final_state = np.asarray(self.x)[:, -1] if self.x is not None else None

    @property
    def stuck_time(self):
        """Total time spent stuck (from the time grid)."""
        t = np.asarray(self.time)
        return float(np.sum(np.diff(t)[self.mode[:-1] == STUCK]))


@dataclass
class _Modes:
    """Mode dynamics: sliding uses (A, B), stuck uses (A0, B0)."""

    A: np.ndarray
    B: np.ndarray
    A0: np.ndarray
    B0: np.ndarray
    vel: int
    gain: float
    fc: float
    fs: float

    def drift(self, mode, u):
        """Constant forcing of the mode: B (u - f) with friction f of the mode."""
        if mode == STUCK:
            return self.B0 * u
        return self.B * (u - mode * self.fc)

    def matrix(self, mode):
        return self.A0 if mode == STUCK else self.A

    def velocity(self, x):
        """The frictional body's velocity."""
        return x[self.vel]

    def off(self, u):
        """The input once the design has ended (after ``t_f``)."""
        return 0.0

    def zero_velocity(self, x):
        """``x`` with the body's velocity set to zero (a copy)."""
        x = np.array(x, dtype=float)
        x[self.vel] = 0.0
        return x

    def applied(self, x, u):
        """u_s of Eq. (3): the non-friction force on the frictional body."""
        return self.A[self.vel] @ x / self.gain + u

    def after_zero_velocity(self, x, u):
        """Mode at an instant of zero velocity (stick, or slide in the force's sense)."""
        us = self.applied(x, u)
        if abs(us) <= self.fs:
            return STUCK
        return SLIDING_POSITIVE if us > 0 else SLIDING_NEGATIVE

    def monitor(self, mode, x, u):
        """Event function: positive inside the mode, crossing zero at its end."""
        if mode == STUCK:
            return self.fs - abs(self.applied(x, u))
        return mode * x[self.vel]

    def rate(self, mode, x, u):
        """Time derivative of the smooth quantity behind :meth:`monitor`.

        Sliding: the acceleration of the frictional body; stuck: the rate of
        change of the force on it.  A sign change between two sub-steps
        brackets an extremum, where the monitor may touch zero and recover
        within the sub-step (a stick event that a sign test would miss).
        """
        xdot = self.matrix(mode) @ x + self.drift(mode, u)
        if mode == STUCK:
            return self.A[self.vel] @ xdot / self.gain
        return xdot[self.vel]


class _GeneralModes(_Modes):
    """Modes of a general plant (:mod:`ctrlfric.model.general`): several controls, friction
    through its own column ``b_f`` on the body of velocity ``c_v . x``.

    Stuck, the clamped model ``(P A, P B)`` holds ``c_v . x = 0``; ``u_s`` is
    ``c_v . (A x + B u) / (c_v . b_f)``.  Inputs are vectors of the controls.
    """

    def __init__(self, plant, fc, fs):
        A0, B0 = plant.clamped()
        super().__init__(plant.A, plant.B, A0, B0, None, plant.gain, fc, fs)
        self.cv = plant.velocity_row
        self.bf = plant.friction_column
        unit = np.flatnonzero(self.cv)
        self.unit = int(unit[0]) if unit.size == 1 and self.cv[unit[0]] == 1.0 else None

    def velocity(self, x):
        return self.cv @ x

    def off(self, u):
        return np.zeros_like(u)

    def zero_velocity(self, x):
        x = x - self.bf * (self.cv @ x / self.gain)
        if self.unit is not None:
            x[self.unit] = 0.0
        return x

    def drift(self, mode, u):
        if mode == STUCK:
            return self.B0 @ u
        return self.B @ u - mode * self.fc * self.bf

    def applied(self, x, u):
        return self.cv @ (self.A @ x + self.B @ u) / self.gain

    def monitor(self, mode, x, u):
        if mode == STUCK:
            return self.fs - abs(self.applied(x, u))
        return mode * (self.cv @ x)

    def rate(self, mode, x, u):
        xdot = self.matrix(mode) @ x + self.drift(mode, u)
        if mode == STUCK:
            return self.cv @ (self.A @ xdot) / self.gain
        return self.cv @ xdot


class _FreeModes(_GeneralModes):
    """A plant without friction (or without a frictional body): one linear mode whose
    monitor never ends it, so the simulation is the exact ZOH flow on its sub-steps, with
    no event search (a frictionless chain's driven body turns at every oscillation, and
    searching each turn made a 6-mass verification take 100 s)."""

    def __init__(self, plant):
        n = plant.nstates
        B = np.asarray(plant.B, dtype=float).reshape(n, -1)
        _Modes.__init__(self, plant.A, B, plant.A, B, None, 1.0, 0.0, 0.0)
        self.cv, self.bf, self.unit = np.zeros(n), np.zeros(n), None

    def drift(self, mode, u):
        return self.B @ np.atleast_1d(u)

    def monitor(self, mode, x, u):
        return 1.0

    def rate(self, mode, x, u):
        return 1.0


class _ExactFlow:
    """Exact affine flows x(t) = Phi(t) x + Gamma(t) b per mode, cached by step."""

    def __init__(self, modes):
        self.modes = modes
        self.cache = {}
        nx = modes.A.shape[0]
        self.nx = nx

    def propagator(self, mode, tau):
        key = (mode, tau)
        hit = self.cache.get(key)
        if hit is None:
            hit = zoh_flows(self.modes.matrix(mode), np.eye(self.nx), [tau])[0]
            if len(self.cache) >= 4096:
                self.cache.clear()
            self.cache[key] = hit
        return hit

    def advance(self, mode, x, u, duration, substep, detect=True):
        """Advance until ``duration`` or the mode's event; return (tau, x, ts, xs)."""
        m = self.modes
        b = m.drift(mode, u)
        # whole sub-steps of one length (their propagator is reused across intervals and
        # calls), then the remainder
        if duration <= substep:
            steps = [duration]
        else:
            nfull = int(np.floor(duration / substep * (1 + 1e-12)))
            rest = duration - nfull * substep
            steps = [substep] * nfull + ([rest] if rest > 1e-12 * duration else [])
            if rest <= 1e-12 * duration:  # absorb the rounding into the last step
                steps[-1] = duration - (nfull - 1) * substep
        ts, xs = [], []
        xa, ta = x, 0.0
        ga = m.monitor(mode, xa, u)
        for h in steps:
            Phi, Gam = self.propagator(mode, h)
            xb = Phi @ xa + Gam @ b
            tb = ta + h
            gb = m.monitor(mode, xb, u)

            def at(tau, xa=xa):
                if tau <= 0:
                    return xa
                P, G = self.propagator(mode, tau)
                return P @ xa + G @ b

            def g(tau):
                return m.monitor(mode, at(tau), u)

            end = h  # search interval of the crossing
            if detect and ga > 0 and gb > 0:
                # both ends inside the mode: an interior extremum may still touch zero
                ra, rb = m.rate(mode, xa, u), m.rate(mode, xb, u)
                if ra * rb < 0:
                    star = brentq(lambda tau: m.rate(mode, at(tau), u), 0.0, h,
                                  xtol=1e-15 * max(h, 1e-300), rtol=1e-15)
                    self.cache.pop((mode, star), None)
                    if g(star) <= 0:
                        gb, end = g(star), star
            if detect and (gb < 0 or (gb == 0 and ga > 0)):
                if ga > 0:
                    tau = brentq(g, 0.0, end, xtol=1e-15 * max(h, 1e-300), rtol=1e-15)
                else:  # started on the boundary: find where the state leaves and returns
                    taus = h * np.arange(1, 17) / 16
                    vals = [g(t) for t in taus]
                    for t in taus:
                        self.cache.pop((mode, t), None)
                    first = next((i for i, v in enumerate(vals) if v > 0), None)
                    if first is None:
                        tau = 0.0  # the mode cannot even start
                    else:
                        back = next(i for i in range(first + 1, 16) if vals[i] <= 0)
                        tau = brentq(g, taus[first], taus[back], xtol=1e-15 * h, rtol=1e-15)
                xe = at(tau)
                self.cache.pop((mode, tau), None)
                ts.append(ta + tau)
                xs.append(xe)
                return ta + tau, xe, ts, xs
            ts.append(tb)
            xs.append(xb)
            xa, ta, ga = xb, tb, gb
        return None, xa, ts, xs


_FLOWS = {}


def _shared_flow(modes):
    """An :class:`_ExactFlow` for these mode matrices, kept between calls (its cache of
    propagators then serves repeated simulations of one plant, as in shooting)."""
    key = (modes.A.tobytes(), modes.B.tobytes(), modes.A0.tobytes(), modes.vel, modes.gain,
           modes.fc, modes.fs)
    flow = _FLOWS.get(key)
    if flow is None:
        if len(_FLOWS) >= 8:
            _FLOWS.pop(next(iter(_FLOWS)))
        flow = _FLOWS[key] = _ExactFlow(modes)
    return flow


class _IvpFlow:
    """The same hybrid model integrated by solve_ivp (independent check)."""

    def __init__(self, modes, rtol=1e-12, atol=1e-16):
        self.modes, self.rtol, self.atol = modes, rtol, atol

    def advance(self, mode, x, u, duration, substep, detect=True):
        m = self.modes
        A, b = m.matrix(mode), m.drift(mode, u)

        def event(t, y):
            return m.monitor(mode, y, u)

        def extremum(t, y):  # the monitor's rate: zero where it may touch zero and recover
            return m.rate(mode, y, u)

        event.terminal = True
        event.direction = -1
        atol = self.atol * max(float(np.max(np.abs(x))), 1.0)
        sol = solve_ivp(lambda t, y: A @ y + b, (0.0, duration), x, method="DOP853",
                        rtol=self.rtol, atol=atol,
                        events=[event, extremum] if detect else None,
                        max_step=substep, dense_output=detect)
        ts, xs = list(sol.t[1:]), list(sol.y.T[1:])
        if not detect:
            return None, sol.y[:, -1], ts, xs
        # an extremum below zero: the monitor crossed zero before it, within one step
        end = float(sol.t_events[0][0]) if sol.status == 1 and sol.t_events[0].size else None
        start = 0.0
        for tx in sol.t_events[1]:
            if end is not None and tx >= end:
                break
            if tx > 0 and m.monitor(mode, sol.sol(tx), u) < 0:
                f = lambda t: m.monitor(mode, sol.sol(t), u)  # noqa: E731
                te = brentq(f, start, tx, xtol=1e-15) if f(start) > 0 else start
                keep = [i for i, t in enumerate(ts) if t < te]
                return te, sol.sol(te), [ts[i] for i in keep], [xs[i] for i in keep]
            start = float(tx)
        if end is not None and end > 0:
            return end, sol.y_events[0][0], ts, xs
        if end is not None:  # the mode ends where it starts (it had been taken for no event,
            # the whole state frozen for the rest of the interval: 14 ms on a random chain)
            return 0.0, np.asarray(x, dtype=float), [], []
        return None, sol.y[:, -1], ts, xs


def _boundary_step(modes, flow, x, u, duration, substep):
    """One sub-step from zero velocity where mode switches end at once (``(mode, advance)``).

    The body is on the stick-slip boundary: the force on it is ``f_s`` to
    within rounding.  Where it is at least ``(1 - BOUNDARY_RTOL) f_s``, a slide
    in its sense is tried: integrated over the sub-step without event
    detection, it is kept when the body keeps moving that way (its velocity
    positive at the end and nowhere below ``-1e-12`` of its largest, as when
    the force goes on rising).  Otherwise the body is held stuck.  With
    ``f_s = f_c`` a breakaway force barely above ``f_s`` accelerates the body
    by rounding-sized amounts: ``method='ivp'`` saw its velocity cross zero
    again at once, or stick and break away again at once, and held it stuck a
    sub-step where the exact flow slides on, a final position 4e-3 L off the
    exact simulation on a random chain.
    """
    x = modes.zero_velocity(x)
    force = modes.applied(x, u)
    if force != 0 and abs(force) >= (1 - BOUNDARY_RTOL) * modes.fs:
        mode = SLIDING_POSITIVE if force > 0 else SLIDING_NEGATIVE
        step = flow.advance(mode, x, u, duration, substep, detect=False)
        v = mode * np.array([modes.velocity(s) for s in step[3]])
        if v.size and v[-1] > 0 and v.min() >= -1e-12 * v.max():
            return mode, step
    return STUCK, flow.advance(STUCK, x, u, duration, substep, detect=False)


def _input_grid(time, inputs):
    t = finite_array(time, "time", ndim=1)
    if t.size < 2 or np.any(np.diff(t) <= 0):
        raise CtrlfricError("time must be an increasing grid with at least two points")
    u = finite_array(inputs, "inputs").ravel()
    if u.size == t.size:
        u = u[:-1]
    if u.size != t.size - 1:
        raise CtrlfricError(f"inputs must have len(time) - 1 = {t.size - 1} values "
                            f"(one per interval) or len(time) = {t.size}, got {u.size}")
    return t, u


def _simulation(modes, t, u, method):
    """The flow that advances the modes (``method``) and the sub-step (16 a period of the
    fastest mode), the simulation's length checked."""
    if method == "exact":
        flow = _shared_flow(modes)
    elif method == "ivp":
        flow = _IvpFlow(modes)
    else:
        raise CtrlfricError(f"method must be 'exact' or 'ivp', got {method!r}")
    if isinstance(modes, _FreeModes):
        # no friction, no events: each interval is one exact step, however long the hold
        # (a frictionless design held 2.3e4 s over a 0.03 s mode asked for 1.4e7 sub-steps)
        return flow, np.inf
    eig = np.abs(np.linalg.eigvals(modes.A))
    wmax = eig.max() if eig.size and eig.max() > 0 else 0.0
    substep = 2 * np.pi / wmax / 16 if wmax > 0 else np.inf
    substeps = (t[-1] - t[0]) / substep
    # a grid that resolves the fastest mode (intervals up to half its period) needs at most
    # 8 a grid interval: only a longer hold of the input counts against the limit
    limit = max(get("simulate.max_substeps"), 16 * len(u))
    if substeps > limit:
        raise CtrlfricError(
            f"the stick-slip simulation needs {substeps:.3g} sub-steps (16 per period of "
            f"the fastest mode, {2 * np.pi / wmax:.3g} s, over {t[-1] - t[0]:.3g} s), more "
            f"than {limit:.3g} (ctrlfric.config 'simulate.max_substeps', or 16 a grid "
            "interval): hold the input for shorter intervals (a grid that resolves the "
            "mode), or raise that limit")
    return flow, substep


def friction_response(sys, time, inputs, friction=None, initial_state=0, *, x0=None,
                      method="exact", rest_velocity=0.0):
    """Response of the plant with static and Coulomb friction, the paper's equations (2)-(3).

    python-control names its simulations ``*_response`` (``forced_response``,
    ``input_output_response``); :func:`simulate_friction` is the same function
    under ctrlfric's first name.

    Parameters
    ----------
    sys : control.StateSpace or MassSpringChain
        Continuous plant with collocated input and friction (see
        :func:`ctrlfric.design_rest_to_rest`).
    time : array_like
        Increasing time grid; the input is held constant on each interval.
    inputs : array_like
        One value per interval (``len(time) - 1``), or ``len(time)`` values
        whose last one is ignored (python-control's zero-order-hold layout).
    friction : Friction, optional
        Friction forces; None (or zero forces) means frictionless: one linear mode,
        simulated exactly without a search for stick or slip events.
    initial_state : array_like or 0, optional
        Initial state (alias ``x0``); 0 means rest at the origin.
    method : {'exact', 'ivp'}
        Exact piecewise matrix exponentials, or solve_ivp (DOP853).
    rest_velocity : float, optional
        A sliding body whose speed at a grid point (where the input changes) is at
        most this (physical units), and whose force there friction can hold
        (``|u_s| <= f_s``), is at rest from that point: the resolution of a sampled
        input that brings the body to rest *at* a sample (a design of a
        :class:`~ctrlfric.MotionSchedule` holds its velocity at zero there to the LP's
        tolerance, 3e-14 m/s on a 2-mass chain, and a force between ``f_c`` and
        ``f_s`` after it would keep such a body sliding for ever).  Default 0: only
        an exact zero.  The verification of a general design passes ``1e-9 L /
        t_f``, whose effect on the final position is at most ``1e-9 L``.

    Returns
    -------
    FrictionResponseData
        Time points are the grid, the sub-steps and the event times; the
        ``mode`` trace and the ``events`` list give the stick/slip history.
        Without friction (``friction`` None or zero) each interval is one exact
        step: the time points are the grid.

    Raises
    ------
    CtrlfricError
        Bad grid, inputs or state, or an unknown method; or a simulation of
        more sub-steps (``16`` a period of the fastest mode) than
        ``ctrlfric.config`` ``'simulate.max_substeps'`` (200,000 by default,
        a minute or two of simulation) and 16 a grid interval: an input held for many
        periods of a fast mode (a grid that resolves the mode needs at most
        8 an interval).  A frictionless simulation has no sub-steps and no
        such limit.

    Notes
    -----
    The exact method is accurate to round-off between events; events are
    located to machine precision on a sub-step grid of at most a sixteenth of
    the shortest natural period, so two velocity zeros closer than that can be
    missed.

    Examples
    --------
    >>> import numpy as np, ctrlfric as cf
    >>> sys = cf.mass_spring_chain([1.0], [])
    >>> resp = cf.friction_response(sys, [0, 1, 3], [2.0, 0.0],
    ...                             cf.Friction(static=1.5, coulomb=1.0))
    >>> resp.events[0][1], round(float(resp.events[0][0]), 6)  # v = 1 at t = 1, stops at 2
    ('stick', 2.0)
    >>> round(float(resp.final_state[0]), 6)  # 0.5 + 0.5 m
    1.0
    """
    initial_state = keyword_alias(initial_state, x0, "initial_state", "x0", default=0)
    rest_velocity = finite_scalar(rest_velocity, "rest_velocity", nonnegative=True)
    friction = friction if friction is not None else Friction.none()
    if not isinstance(friction, Friction):
        raise CtrlfricError("friction must be a ctrlfric.Friction (or None)")
    if _general(sys, friction):
        return _general_response(sys, time, inputs, friction, initial_state, method,
                                 rest_velocity)
    plant = frictional_plant(sys)
    t, u = _input_grid(time, inputs)
    x = state_vector(initial_state, plant.nstates, "initial_state")
    modes = _FreeModes(plant) if friction.is_zero else _collocated_modes(plant, friction)
    return _hybrid_response(sys, modes, t, u, x, method, [u[0]], rest=rest_velocity)


def _general(sys, friction):
    """The plant needs the general reading (:mod:`ctrlfric.model.general`): friction placed
    by name, several inputs, or an input that does not push one body."""
    if friction.located:
        return True
    ss = sys.statespace() if hasattr(sys, "statespace") else sys
    if isinstance(ss, ct.StateSpace) and ss.ninputs != 1:
        return True
    if isinstance(ss, ct.StateSpace) and friction.is_zero:
        B = np.asarray(ss.B, float).ravel()
        return np.count_nonzero(B) != 1
    return False


def _collocated_modes(plant, friction):
    vel = plant.velocity_index
    A0 = plant.A.copy()
    A0[vel] = 0.0
    B0 = plant.B.copy()
    B0[vel] = 0.0
    return _Modes(plant.A, plant.B, A0, B0, vel, plant.input_gain, friction.coulomb,
                  friction.static)


def _general_inputs(time, inputs, m):
    """The grid and the controls per interval, shape ``(N, m)``."""
    t = finite_array(time, "time", ndim=1)
    if t.size < 2 or np.any(np.diff(t) <= 0):
        raise CtrlfricError("time must be an increasing grid with at least two points")
    u = finite_array(inputs, "inputs")
    if u.ndim == 1 and m == 1:
        u = u[None, :]
    if u.ndim != 2 or u.shape[0] != m:
        raise CtrlfricError(f"inputs must have shape (ncontrols, N) = ({m}, {t.size - 1}) "
                            f"for this plant's controls, got {u.shape}")
    if u.shape[1] == t.size:
        u = u[:, :-1]
    if u.shape[1] != t.size - 1:
        raise CtrlfricError(f"inputs need len(time) - 1 = {t.size - 1} columns (one per "
                            f"interval) or len(time) = {t.size}, got {u.shape[1]}")
    return t, u.T


def _general_response(sys, time, inputs, friction, initial_state, method, rest=0.0):
    """:func:`friction_response` of a general plant (inputs: the controls, ``(m, N)``)."""
    plant = general_plant(sys, friction)
    t, u = _general_inputs(time, inputs, plant.ncontrols)
    x = state_vector(initial_state, plant.nstates, "initial_state")
    if plant.frictional:
        modes = _GeneralModes(plant, friction.coulomb, friction.static)
    else:  # no frictional body: one linear mode, no events
        modes = _FreeModes(plant)
    return _hybrid_response(plant.sys, modes, t, u, x, method, [u[0]], plant=plant,
                            rest=rest)


_limit = threading.local()


@contextlib.contextmanager
def time_limit(deadline):
    """Simulations in the block stop past ``deadline`` (a ``time.perf_counter()`` value;
    None: none) with a :class:`~ctrlfric.VerificationError`: the design's one time limit
    (``design.max_seconds``) bounds its verification too.  Nested limits keep the
    earliest; the limit is per thread.

    Examples
    --------
    >>> import time, ctrlfric as cf
    >>> with time_limit(time.perf_counter() - 1.0):
    ...     cf.friction_response(cf.mass_spring_chain([1.0], []), [0, 1], [1.0])
    Traceback (most recent call last):
    ...
    ctrlfric.exceptions.VerificationError: the stick-slip simulation passed the time limit ...
    """
    previous = getattr(_limit, "deadline", None)
    if deadline is not None and previous is not None:
        deadline = min(deadline, previous)
    _limit.deadline = previous if deadline is None else deadline
    try:
        yield
    finally:
        _limit.deadline = previous


def _check_time_limit(at):
    """Raise when the simulation has passed the time limit of :func:`time_limit`."""
    deadline = getattr(_limit, "deadline", None)
    if deadline is not None and perf_counter() > deadline:
        raise VerificationError(f"the stick-slip simulation passed the time limit of its "
                                f"design at t = {at:.6g} s of the input (ctrlfric.config "
                                "'design.max_seconds')")


def _hybrid_response(sys, modes, t, u, x, method, first_input, plant=None, rest=0.0):
    """The event-driven simulation of :func:`friction_response` on given modes (``rest``
    its ``rest_velocity``)."""
    flow, substep = _simulation(modes, t, u, method)
    rest = 0.0 if isinstance(modes, _FreeModes) else rest  # no frictional body to hold
    vel = modes.velocity(x)
    if vel != 0 or isinstance(modes, _FreeModes):
        mode = SLIDING_POSITIVE if vel >= 0 else SLIDING_NEGATIVE
    else:
        mode = modes.after_zero_velocity(x, u[0])
    times, states, trace, inputs_out, events = [t[0]], [x.copy()], [mode], first_input, []

    def record(start, ts, xs, mode, uk):  # the sub-step points of one advance
        times.extend(start + np.asarray(ts))
        states.extend(xs)
        inputs_out.extend([uk] * len(ts))
        trace.extend([mode] * len(ts))

    for k in range(len(u)):
        tk, uk = t[k], u[k]
        _check_time_limit(tk)
        if mode == STUCK and modes.monitor(STUCK, x, uk) < 0:
            mode = modes.after_zero_velocity(x, uk)
            events.append((float(tk), "breakaway"))
            trace[-1] = mode
        elif rest > 0 and mode != STUCK and k and abs(modes.velocity(x)) <= rest and \
                abs(modes.applied(modes.zero_velocity(x), uk)) <= modes.fs:
            x = modes.zero_velocity(x)  # at rest at the sample (rest_velocity)
            mode = STUCK
            events.append((float(tk), "stick"))
            trace[-1] = mode
        remaining = t[k + 1] - tk
        # a mode that lasts no longer than this (rounding of the event times) ends at once
        instant = ZENO_FRACTION * min(remaining, substep)
        zero_run = tiny_run = 0
        while remaining > 0:
            # a mode switch that ends at once, again and again, is the boundary between
            # stick and slip: one sub-step in the mode the force balance picks there (no
            # Zeno chatter; with method='ivp' the modes were seen to last 8e-15 s each,
            # stick, breakaway, stick, ..., 1e12 of them to the end of the interval; a few
            # such steps do occur where the body grazes the boundary and goes on)
            if zero_run >= 3 or tiny_run >= ZENO_RUN:
                step = min(remaining, substep)
                mode, (_, x, ts, xs) = _boundary_step(modes, flow, x, uk, step, substep)
                zero_run = tiny_run = 0
                record(tk, ts, xs, mode, uk)
                tk, remaining = tk + step, remaining - step
                if remaining <= 1e-14 * (t[-1] - t[0]):
                    break
                if mode == STUCK:
                    mode = modes.after_zero_velocity(x, uk)
                continue
            tau, x, ts, xs = flow.advance(mode, x, uk, remaining, substep)
            record(tk, ts, xs, mode, uk)
            if tau is None:
                break
            x = np.array(x, dtype=float)
            if mode == STUCK:
                new = modes.after_zero_velocity(x, uk)
                if new == STUCK:  # numerically on the boundary: nudge past it
                    new = SLIDING_POSITIVE if modes.applied(x, uk) > 0 else SLIDING_NEGATIVE
                kind = "breakaway"
            else:
                x = modes.zero_velocity(x)
                # at rest at the final time the input has ended (it is off after t_f):
                # the body stays ('stick') unless the springs alone break it away
                final = k == len(u) - 1 and remaining - tau <= 1e-14 * (t[-1] - t[0])
                new = modes.after_zero_velocity(x, modes.off(uk) if final else uk)
                kind = "stick" if new == STUCK else "reversal"
            events.append((float(tk + tau), kind))
            zero_run = zero_run + 1 if tau == 0 else 0
            tiny_run = tiny_run + 1 if tau <= instant else 0
            trace[-1] = new
            mode = new
            tk, remaining = tk + tau, remaining - tau
            if remaining <= 1e-14 * (t[-1] - t[0]):
                break
        if times[-1] != t[k + 1]:  # guarantee the grid point itself is present
            times[-1] = t[k + 1]
    times = np.asarray(times)
    X = np.asarray(states).T
    sysobj = sys.statespace() if hasattr(sys, "statespace") else sys
    if plant is None:
        U = np.asarray(inputs_out)[None, :]
        D, labels = np.asarray(sysobj.D), sysobj.input_labels
    else:  # the controls only (the friction input is internal)
        U = np.asarray(inputs_out).T
        D = np.asarray(sysobj.D)[:, plant.control_columns]
        labels = plant.control_labels
    Y = np.asarray(sysobj.C) @ X + D @ U
    return FrictionResponseData(
        times, Y, X, U, issiso=False, output_labels=sysobj.output_labels,
        state_labels=sysobj.state_labels, input_labels=labels,
        title="Stick-slip simulation", mode=np.asarray(trace), events=events)


#: ctrlfric's first name of :func:`friction_response` (kept: the same function)
simulate_friction = friction_response
