"""The rest-to-rest manoeuvre of a general plant (:mod:`ctrlfric.model.general`).

:class:`GeneralManoeuvre` is the general plant's counterpart of
:class:`~ctrlfric.model.manoeuvre.Manoeuvre`, validated once: bounds per
control, end states that are equilibria (with the controls that hold them),
the move length ``L`` (the largest change of an output), the time scale ``T``
and a state scale that does not depend on the state basis.

The state scale ``D_i`` is the smaller of two sizes, raised to a thousandth of
the end states' size (``END_STATE_SCALES``: the LP's absolute tolerance keeps
its digits on a move far from the origin).  One is the reach
``sqrt(u^T (W_T)_ii T)``, with ``W_T`` the controllability Gramian over ``T`` of
the controls scaled by their spans: the size state ``i`` reaches under inputs of
full size over ``T``.  The other is ``L / O_i``, where ``O_i`` is the largest
move within ``T`` of an output the manoeuvre changes, in the free response from
a unit value of state ``i``.  An error of ``D_i`` in state ``i`` then moves no
such output by more than ``L`` within ``T``, in any basis: in the paper's
``[q; qdot]`` basis it is ``L`` for a position and about ``L / T`` for a
velocity (the paper engine's scaling).  In a random basis of a stiff chain the
reach alone (1e2-1e3 ``L``, a light mass's velocity under full force) had let a
1e-9 check stand for 1.4-4e-6 ``L``.  The accuracy a user gets: the final state
within ``verify.linear_rtol`` of ``D`` per state, that is each changed output
within that share of ``L`` times the number of states, at rest.
"""

from dataclasses import dataclass, field

import numpy as np

from ..exceptions import CtrlfricError, ModelError
from ..validation import finite_array, state_vector
from .exponential import SLOW_MODE_RTOL, zoh_flows
from .friction import Friction, FrictionForces
from .general import GeneralPlant, general_plant

__all__ = ["GeneralManoeuvre", "MOTIONS", "needs_general_design"]

#: ``motion=`` values: the paper's forward-only class, or any motion
MOTIONS = ("forward", "any")
#: fewest intervals of the quadrature of the state scale (the Gramian and the free response)
GRAMIAN_POINTS = 200
#: ... and at least this many a period of the fastest mode, ...
SCALE_POINTS_PER_PERIOD = 16
#: ... up to this many
MAX_GRAMIAN_POINTS = 2000
#: the state scale is at least the end states' size over this
END_STATE_SCALES = 1e3
#: decades of ``t`` the time scale's step reach is searched over (either way)
REACH_SPAN = 40
#: bisections of the time at which a step reaches an output's change
REACH_BISECTIONS = 20
#: largest relative residual of ``A x + B u = 0`` at an end state
EQUILIBRIUM_RTOL = 1e-9


def needs_general_design(sys, friction, umax=None, umin=None):
    """True for a plant outside the paper's class (read by :mod:`ctrlfric.model.general`).

    That is: friction placed by name (``Friction(velocity=..., input=...)``);
    several inputs, or bounds given per input; a single input that does not
    enter exactly one state equation (a modal basis); or friction on a plant
    where the state the input enters is not the derivative of a position (a
    motor whose input is a voltage and whose state is a current).

    Examples
    --------
    >>> import ctrlfric as cf
    >>> chain = cf.mass_spring_chain([1.0, 2.0], 3.0)
    >>> needs_general_design(chain, cf.Friction(1, 1))
    False
    >>> needs_general_design(chain, cf.Friction(1, 1, velocity='v2', input='Ff'))
    True
    """
    if friction is not None and not isinstance(friction, Friction):
        return False  # the paper's reader gives the error
    if friction is not None and friction.located:
        return True
    if np.ndim(umax) > 0 or np.ndim(umin) > 0:
        return True
    ss = sys.statespace() if hasattr(sys, "statespace") else sys
    if not hasattr(ss, "ninputs") or not hasattr(ss, "B"):
        return False  # the paper's reader gives the error
    if ss.ninputs != 1:
        return True
    B = np.asarray(ss.B, float).ravel()
    nonzero = np.flatnonzero(B)
    if nonzero.size != 1:
        return True
    if friction is not None and not friction.is_zero:
        A = np.asarray(ss.A, float)
        unit = np.zeros(A.shape[0])
        unit[nonzero[0]] = 1.0
        has_position = any(np.array_equal(A[i], unit) and B[i] == 0 for i in range(A.shape[0]))
        return not has_position
    return False


def _per_control(value, m, name, default=None):
    if value is None:
        return None if default is None else np.asarray(default, float)
    arr = finite_array(value, name).ravel()
    if arr.size == 1:
        return np.full(m, float(arr[0]))
    if arr.size != m:
        raise CtrlfricError(f"{name} needs one value per control ({m}), got {arr.size}")
    return arr


def _step_reach(plant, span, t):
    """Per output, how far a step of every control at full size (each in its better sense)
    moves it by time ``t``: ``sum_j |C Gamma_j(t)| span_j`` with ``Gamma(t)`` the ZOH
    input matrix over ``t`` (one matrix exponential, so the basis does not matter)."""
    return np.abs(_outputs(plant) @ zoh_flows(plant.A, plant.B, [t])[0][1]) @ span


def _outputs(plant):
    """The plant's ``C`` (the identity where it has no outputs)."""
    C = np.asarray(plant.sys.C, float)
    return C if C.shape[0] else np.eye(plant.A.shape[0])


def _moved_outputs(plant, move):
    """The rows of ``C`` whose outputs the manoeuvre ``move`` changes (those of the states
    it changes where it changes no output): a velocity output at rest at both ends is no
    measure of a position's error."""
    C = _outputs(plant)
    change = np.abs(C @ move)
    if not change.max() > 0:
        C, change = np.eye(move.size), np.abs(move)
    return C[change > 1e-12 * change.max()]


def _time_scale(plant, change, span):
    """``T``: the larger of half the slowest mode's period and the time a step of the
    controls at full size takes to move the outputs by their changes ``change`` (the
    slowest of the outputs that change; a velocity output that starts and ends at rest
    does not count, nor one a step never moves that far within ``REACH_SPAN`` decades).

    The step's reach is computed by one matrix exponential per ``t`` tried (doubling,
    then ``REACH_BISECTIONS`` bisections), not from Markov parameters ``C A^r B``: in a
    state basis that mixes stiff modes those lose every digit to rounding (a 3-mass
    chain in a random basis read a relative degree of 2 for its far mass from a
    rounding error of 1e-10 and took ``T`` = 2e5 s for 1.2 s)."""
    A = plant.A
    w = np.abs(np.linalg.eigvals(A))
    # rigid-body modes: eigenvalues of a nilpotent block in another basis are only zero to
    # the square root of rounding (1e-8 |A|), so modes below 1e-6 |A| count as rigid
    slow = w[w > SLOW_MODE_RTOL * max(np.linalg.norm(A, 2), 1e-300)]
    half_period = float(np.pi / slow.min()) if slow.size else 0.0
    target = np.abs(change)
    pending = target > 1e-12 * target.max()
    if not pending.any():
        return half_period
    fast = float(w.max()) if w.size else 0.0
    t = 1.0 / fast if fast > 0 else 1.0
    reach = 0.0
    # the first doubling of t at which each pending output is reached, then bisection
    for _ in range(2 * REACH_SPAN):  # shrink until none is reached yet
        if not np.any(_step_reach(plant, span, t)[pending] >= target[pending]):
            break
        t *= 0.5
    lo = t
    for _ in range(4 * REACH_SPAN):
        if not pending.any():
            break
        t = 2.0 * lo
        reached = pending & (_step_reach(plant, span, t) >= target)
        for i in np.flatnonzero(reached):
            a, b = lo, t
            for _ in range(REACH_BISECTIONS):
                mid = 0.5 * (a + b)
                a, b = (a, mid) if _step_reach(plant, span, mid)[i] >= target[i] else (mid, b)
            reach = max(reach, b)
        pending &= ~reached
        lo = t
    return max(half_period, reach) if reach > 0 else (half_period or 1.0)


def _state_scales(plant, span, T, x0, xf, length):
    """``(D, D_lp)``: the basis-free state scale of the module notes (per state the smaller
    of its reach ``sqrt(u^T (W_T)_ii T)`` and ``L / O_i``, with ``O_i`` the largest move
    over ``[0, T]`` of an output that the manoeuvre changes in the free response from a
    unit value of that state, raised to the end states' size over ``END_STATE_SCALES``),
    and the LP's variable scale (the reach raised to the end states' size)."""
    Bs = plant.B * span[None, :]
    C = _moved_outputs(plant, xf - x0)
    # trapezoidal rule on GRAMIAN_POINTS or more intervals (SCALE_POINTS_PER_PERIOD a
    # period of the fastest mode, up to MAX_GRAMIAN_POINTS): the scale needs the size, not
    # digits (Van Loan's exponential overflows where the plant has fast stable modes); a
    # grid of p points a period sees a mode's peak to cos(pi / p), 2 % at 16
    fastest = float(np.abs(np.linalg.eigvals(plant.A)).max())
    points = int(np.clip(np.ceil(SCALE_POINTS_PER_PERIOD * T * fastest / (2 * np.pi)),
                         GRAMIAN_POINTS, MAX_GRAMIAN_POINTS))
    step = zoh_flows(plant.A, Bs, [T / points])[0][0]
    F = Bs.copy()
    W = 0.5 * F @ F.T
    free = np.eye(plant.A.shape[0])
    seen = np.abs(C).max(axis=0)
    for j in range(1, points + 1):
        F = step @ F
        W += (0.5 if j == points else 1.0) * F @ F.T
        free = step @ free
        seen = np.maximum(seen, np.abs(C @ free).max(axis=0))
    W *= T / points
    reach = np.sqrt(np.clip(np.diag(W), 0.0, None) * T)
    # an error of D_i in state i moves no output by more than L within T
    with np.errstate(divide="ignore"):
        observed = np.where(seen > 0, length / seen, np.inf)
    # an end state far from the origin (a move of 1 mm at 100 m) would leave the LP's
    # absolute tolerance no digits: no end state is more than END_STATE_SCALES scales
    ends = np.maximum(np.abs(x0), np.abs(xf))
    scale = np.maximum(np.minimum(reach, observed), ends / END_STATE_SCALES)
    variable = np.maximum(reach, ends)
    return _floored(scale), np.maximum(_floored(variable), _floored(scale))


def _floored(scale):
    """``scale`` with its entries below 1e-12 of the largest (or infinite) raised to it."""
    top = scale[np.isfinite(scale)].max()
    return np.where(np.isfinite(scale) & (scale > 1e-12 * top), scale, top)


@dataclass(frozen=True, eq=False)
class GeneralManoeuvre(FrictionForces):
    """A rest-to-rest manoeuvre of any plant, validated once.

    Parameters
    ----------
    sys : control.StateSpace or MassSpringChain
    final_state, initial_state : array_like
        End states (``initial_state`` 0 is the origin); both must be
        equilibria that the controls can hold.
    umax, umin : float or sequence
        Bounds per control (a scalar for all); default ``umin = -umax``.
    friction : Friction, optional
        See :func:`ctrlfric.general_plant`.
    motion : {'forward', 'any'}
        ``'forward'``: the body slides only in the sense of its move (the
        paper's class); ``'any'``: it may stop and move backwards.

    Attributes
    ----------
    plant : GeneralPlant
    initial_state, final_state, umin, umax : ndarray
    span : ndarray
        ``max(|umin_j|, |umax_j|)`` per control.
    hold_initial, hold_final : ndarray
        Controls that hold the end states (the input after ``t_f`` is
        ``hold_final``).
    length : float
        ``L``: the largest change of an output (of a state when there is no
        output).
    direction : float
        Sense of the frictional body's move (+1 when it does not move).
    time_scale : float
        ``T`` (see ``_time_scale``).
    state_scale : ndarray
        ``D`` of the module notes: what the final state's accuracy is measured in.
    variable_scale : ndarray
        The scale of the LPs' state variables: the reach, raised to the end states'
        size and to ``D`` (uniform in the dynamics, where ``D`` alone made the state
        equations' coefficients span 1 to 2e3 and HiGHS fail on a 5-mass chain).

    Raises
    ------
    ModelError
        A plant that :func:`ctrlfric.general_plant` refuses.
    CtrlfricError
        Bounds of the wrong length or ``umin >= umax``; end states of the
        wrong length, equal, or not equilibria (or held only outside the
        bounds); an unknown ``motion``; ``motion='forward'`` with a body
        that does not move.

    Examples
    --------
    >>> import ctrlfric as cf
    >>> man = GeneralManoeuvre(cf.mass_spring_chain([1.0, 1.0], 1.0), [1, 1, 0, 0], umax=2)
    >>> man.length, man.span.tolist(), man.plant.control_labels
    (1.0, [2.0], ['u'])
    """

    sys: object
    final_state: np.ndarray
    initial_state: np.ndarray = 0
    umax: object = field(default=None, kw_only=True)
    umin: object = field(default=None, kw_only=True)
    friction: Friction = field(default=None, kw_only=True)
    motion: str = field(default="any", kw_only=True)
    plant: GeneralPlant = field(init=False, repr=False)
    span: np.ndarray = field(init=False, repr=False)
    hold_initial: np.ndarray = field(init=False, repr=False)
    hold_final: np.ndarray = field(init=False, repr=False)
    length: float = field(init=False)
    direction: float = field(init=False)
    time_scale: float = field(init=False)
    state_scale: np.ndarray = field(init=False, repr=False)
    variable_scale: np.ndarray = field(init=False, repr=False)

    def __post_init__(self):
        put = object.__setattr__
        if self.motion not in MOTIONS:
            raise CtrlfricError(f"motion must be one of {MOTIONS}, got {self.motion!r}")
        friction = self.friction
        if friction is not None and not isinstance(friction, Friction):
            raise ModelError(f"friction must be a ctrlfric.Friction or None, got {friction!r}")
        plant = general_plant(self.sys, friction)
        put(self, "plant", plant)
        put(self, "sys", plant.sys)
        put(self, "friction", friction)  # as given: a zero friction still names its input
        self._bounds(plant)
        if self.final_state is None:
            raise CtrlfricError("give final_state (or xf), the state to move to")
        x0 = state_vector(self.initial_state, plant.nstates, "initial_state")
        xf = state_vector(self.final_state, plant.nstates, "final_state")
        put(self, "initial_state", x0)
        put(self, "final_state", xf)
        put(self, "hold_initial", self._hold(x0, "initial_state"))
        put(self, "hold_final", self._hold(xf, "final_state"))
        C = np.asarray(plant.sys.C, float)
        change = C @ (xf - x0) if C.shape[0] else xf - x0
        length = float(np.max(np.abs(change))) if change.size else 0.0
        if length == 0:
            length = float(np.max(np.abs(xf - x0)))
        if length == 0:
            raise CtrlfricError("initial_state and final_state must differ")
        put(self, "length", length)
        direction = 1.0
        if plant.frictional:
            move = float(plant.position_row @ (xf - x0))
            direction = -1.0 if move < 0 else 1.0
            if self.motion == "forward" and move == 0:
                raise CtrlfricError("with motion='forward' the frictional body must move: it "
                                    "cannot return to its start; use motion='any'")
        put(self, "direction", direction)
        T = _time_scale(plant, change if C.shape[0] else xf - x0, self.span)
        put(self, "time_scale", T)
        accuracy, variables = _state_scales(plant, self.span, T, x0, xf, length)
        put(self, "state_scale", accuracy)
        put(self, "variable_scale", variables)

    def _bounds(self, plant):
        put = object.__setattr__
        m = plant.ncontrols
        if self.umax is None:
            raise CtrlfricError("give umax, the largest input (one per control, or one for all)")
        umax = _per_control(self.umax, m, "umax")
        umin = _per_control(self.umin, m, "umin", default=-umax)
        if np.any(umin >= umax):
            raise CtrlfricError(f"umin must be below umax for every control, got umin="
                                f"{umin.tolist()}, umax={umax.tolist()}")
        put(self, "umax", umax)
        put(self, "umin", umin)
        put(self, "span", np.maximum(np.abs(umin), np.abs(umax)))

    def _hold(self, state, name):
        u, residual = self.plant.hold_input(state)
        if residual > EQUILIBRIUM_RTOL:
            raise CtrlfricError(f"{name} is not an equilibrium of the plant: no constant input "
                                f"holds it (|A x + B u| / (|A| |x|) = {residual:.2e}); a rest-"
                                "to-rest move starts and ends at rest")
        # the hold is known to rounding: eps |A| |x| / |B| (a rigid translation held by
        # u = 0 reads 2e-9 N in a random basis of a stiff chain, |A| = 1e7)
        plant = self.plant
        rounding = 1e-13 * np.linalg.norm(plant.A, 2) * np.linalg.norm(state) / max(
            np.linalg.norm(plant.B, 2), 1e-300)
        tol = 1e-9 * self.span + rounding
        if np.any(u > self.umax + tol) or np.any(u < self.umin - tol):
            raise CtrlfricError(f"holding {name} needs the controls {np.round(u, 6).tolist()}, "
                                "outside the bounds")
        return u

    def scaled_error(self, state):
        """Largest ``|state - final_state| / D``."""
        return float(np.max(np.abs(np.asarray(state, float) - self.final_state)
                            / self.state_scale))

    def bounds_violation(self, inputs):
        """Largest excursion of ``inputs`` (shape ``(m, N)``) beyond the bounds, relative to
        the span."""
        u = np.asarray(inputs, float)
        over = np.maximum(u - self.umax[:, None], self.umin[:, None] - u)
        return float(max(0.0, np.max(over / self.span[:, None])))

    def __repr__(self):
        return (f"GeneralManoeuvre(L={self.length:g}, controls={self.plant.control_labels}, "
                f"friction={self.friction!r}, motion={self.motion!r}, T={self.time_scale:.4g})")
