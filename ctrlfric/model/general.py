"""Any python-control plant read for rest-to-rest design: controls, friction and its body.

The paper's plants are chains whose single input pushes the frictional body
(collocation, Section 2).  :func:`general_plant` reads any controllable
continuous-time :class:`control.StateSpace` instead:

* the **controls** are its inputs, except the one named by
  ``Friction(input=...)``, which is the friction force on the frictional body;
* the frictional body's **velocity** is ``v = c_v . x``: an output named by
  ``Friction(velocity=...)`` (for a model in another state basis; an output
  wins over a state of the same name, since a basis transform keeps the old
  state labels), or a state of that name;
* its **position** ``q = c_q . x`` is found from the model as the row with
  ``dq/dt = v`` and no input entering it;
* while the body slides, friction is the force ``-f_c sgn(v)`` through its
  column ``b_f`` (the bias of Eq. 7); while it is stuck, the model is the
  **clamped** one, ``dx/dt = P (A x + B u)`` with ``P = I - b_f c_v / (c_v . b_f)``,
  which holds ``v = 0`` and leaves every other state moving, and the force
  that friction balances is ``u_s = c_v . (A x + B u) / (c_v . b_f)`` (Eq. 3).
  For a collocated chain ``P`` zeroes the velocity row and ``u_s`` is the
  paper's ``A_v x / b + u``, so the stuck phases are Eq. (15)'s.

A plant without friction needs none of this: any state basis, electrical
states, springs to ground, dampers and several inputs are accepted.
"""

from dataclasses import dataclass

import control as ct
import numpy as np
from scipy.linalg import matrix_balance

from ..exceptions import ModelError, NonCollocatedError
from .friction import Friction

__all__ = ["GeneralPlant", "general_plant", "controllable"]

#: relative residual below which a row found by least squares is exact
ROW_RTOL = 1e-9


@dataclass(frozen=True, eq=False)
class GeneralPlant:
    """A continuous plant read for design: controls, friction column, body rows.

    Attributes
    ----------
    sys : control.StateSpace
        The user's plant.
    A : ndarray, shape (n, n)
    B : ndarray, shape (n, m)
        Columns of the controls (the friction input removed).
    control_labels : list of str
    control_columns : list of int
        Their columns in ``sys.B``.
    friction_column : ndarray, shape (n,), or None
        ``b_f``: how the friction force on the body enters the state
        equations (None without friction).
    velocity_row, position_row : ndarray, shape (n,), or None
        ``c_v`` and ``c_q``: the body's velocity and position.
    velocity_name : str or None
    """

    sys: ct.StateSpace
    A: np.ndarray
    B: np.ndarray
    control_labels: list
    control_columns: list
    friction_column: np.ndarray | None
    velocity_row: np.ndarray | None
    position_row: np.ndarray | None
    velocity_name: str | None

    @property
    def nstates(self):
        """Number of states."""
        return self.A.shape[0]

    @property
    def ncontrols(self):
        """Number of controls."""
        return self.B.shape[1]

    @property
    def frictional(self):
        """The plant has a frictional body."""
        return self.friction_column is not None

    @property
    def gain(self):
        """``c_v . b_f``: the body's acceleration per newton of friction (1 / mass)."""
        return float(self.velocity_row @ self.friction_column)

    def velocity(self, x):
        """The body's velocity ``c_v . x`` of state(s) ``x`` (shape ``(n,)`` or ``(n, k)``)."""
        return self.velocity_row @ np.asarray(x, float)

    def applied_force(self, x, u):
        """``u_s`` of Eq. (3): the force on the body other than friction.

        Parameters
        ----------
        x : array_like, shape (n,) or (n, k)
        u : array_like, shape (m,) or (m, k)
        """
        x = np.asarray(x, float)
        u = np.asarray(u, float)
        return self.velocity_row @ (self.A @ x + self.B @ u) / self.gain

    def force_rows(self):
        """``(r_x, r_u)`` with ``u_s = r_x . x + r_u . u``."""
        return (self.velocity_row @ self.A / self.gain, self.velocity_row @ self.B / self.gain)

    def clamped(self):
        """``(P A, P B)``: the model with the body held (module notes)."""
        P = np.eye(self.nstates) - np.outer(self.friction_column, self.velocity_row) / self.gain
        return P @ self.A, P @ self.B

    def hold_input(self, state):
        """The controls that keep ``state`` at rest (least squares), and the residual
        ``|A x + B u|`` relative to ``|A| |x|`` (0 at an equilibrium)."""
        x = np.asarray(state, float)
        rhs = -self.A @ x
        if self.ncontrols:
            u = np.linalg.lstsq(self.B, rhs, rcond=None)[0]
        else:
            u = np.zeros(0)
        residual = np.linalg.norm(self.A @ x + self.B @ u)
        scale = np.linalg.norm(self.A, 2) * np.linalg.norm(x)
        return u, float(residual / scale) if scale > 0 else float(residual)


#: a mode is lost where the PBH matrix's smallest singular value is below this share of
#: its largest (see :func:`controllable`)
PBH_RTOL = 1e-14


def controllable(A, B, rtol=PBH_RTOL):
    """The PBH test: ``rank [A - lambda I, B] = n`` at every eigenvalue of ``A``.

    Returns the eigenvalues (as a list) at which the rank drops.  The test runs on
    ``A`` balanced (a diagonal similarity of powers of two, which keeps the rank) with
    ``A - lambda I`` and ``B`` each scaled to norm 1, so that units (positions against
    velocities, a stiff spring against a light input) do not read as a lost rank:
    random two- to four-mass chains in random bases, stiffness up to 1e6 N/m, were
    refused by the plain test at ``rtol`` 1e-9 where their smallest singular value is
    5e-9 to 3e-6 of the largest this way.  ``PBH_RTOL`` (1e-14) sits between the two
    kinds of mode seen in random bases: a mode no input reaches reads 2e-17 to 5e-17, a
    weakly moved one 2.5e-9 (a chain on 1e6 N/m springs), 5e-10 (the 300 rad/s mode of
    a 19 kg mass pushed through a 9.3 N s/m damper) and 6e-13 (the 1441 rad/s mode of
    a 5-mass chain on a 6e5 N/m spring, 3e-6 in the chain's own basis).

    Examples
    --------
    >>> import numpy as np
    >>> controllable(np.array([[0.0, 1.0], [0.0, 0.0]]), np.array([[0.0], [1.0]]))
    []
    >>> controllable(np.diag([-1.0, -2.0]), np.array([[1.0], [0.0]]))
    [(-2+0j)]
    """
    A = np.asarray(A, float)
    B = np.asarray(B, float).reshape(A.shape[0], -1)
    n = A.shape[0]
    _, (balance, _) = matrix_balance(A, permute=False, separate=True)
    A = A * balance[None, :] / balance[:, None]
    B = B / balance[:, None]
    norm_a = max(np.linalg.norm(A, 2), 1e-300)
    norm_b = max(np.linalg.norm(B, 2), 1e-300)
    lost = []
    for lam in np.linalg.eigvals(A):
        M = np.hstack([(A - lam * np.eye(n)) / norm_a, B / norm_b])
        s = np.linalg.svd(M, compute_uv=False)
        if s.size < n or s[n - 1] <= rtol * s[0]:
            lost.append(complex(np.round(lam, 12)))
    return lost


def checked_statespace(sys):
    """``(sys, A, B)`` of a continuous-time StateSpace (a chain converted), or ModelError."""
    if hasattr(sys, "statespace"):
        sys = sys.statespace()
    if isinstance(sys, ct.TransferFunction):
        raise ModelError("give the plant as a control.StateSpace (use ct.ss(...)) so that "
                         "its states can be named")
    if not isinstance(sys, ct.StateSpace):
        raise ModelError(f"the plant must be a control.StateSpace or MassSpringChain, got "
                         f"{type(sys).__name__}")
    if not sys.isctime(strict=False) or sys.dt not in (0, None):
        raise ModelError("the plant must be continuous-time (dt=0); ctrlfric discretises "
                         "it itself")
    A, B = np.asarray(sys.A, float), np.asarray(sys.B, float)
    if not (np.all(np.isfinite(A)) and np.all(np.isfinite(B))):
        raise ModelError("the plant matrices contain NaN or inf")
    if A.shape[0] == 0 or B.shape[1] == 0:
        raise ModelError("the plant needs at least one state and one input")
    return sys, A, B


def _velocity_row(sys, A, name):
    """``c_v`` of a named state or output (the velocity of the frictional body)."""
    states, outputs = list(sys.state_labels), list(sys.output_labels)
    # an output first: a state basis transform keeps the state labels of the old basis
    if name in outputs:
        i = outputs.index(name)
        if np.any(np.asarray(sys.D, float)[i] != 0):
            raise ModelError(f"the output {name!r} has a feedthrough (D row nonzero); a "
                             "velocity is a combination of the states only")
        row = np.asarray(sys.C, float)[i].copy()
        if not np.any(row):
            raise ModelError(f"the output {name!r} is zero; it cannot be a velocity")
        return row
    if name in states:
        row = np.zeros(A.shape[0])
        row[states.index(name)] = 1.0
        return row
    raise ModelError(f"Friction(velocity={name!r}) is neither a state nor an output of the "
                     f"plant: states {states}, outputs {outputs}")


def _position_row(A, Ball, velocity_row, name):
    """``c_q`` with ``c_q A = c_v`` and ``c_q B = 0`` (no input moves the position)."""
    n = A.shape[0]
    M = np.hstack([A, Ball]).T
    rhs = np.r_[velocity_row, np.zeros(Ball.shape[1])]
    row = np.linalg.lstsq(M, rhs, rcond=None)[0]
    err = np.linalg.norm(M @ row - rhs)
    # relative to the terms' size: in a random basis of a stiff chain, |A| |c_q| is 1e7
    # times |c_v|, and the residual of an exact position 1e-9 of |c_v| (eps |A| |c_q|)
    size = max(np.linalg.norm(M, 2) * np.linalg.norm(row), np.linalg.norm(velocity_row))
    if err > ROW_RTOL * max(size, 1e-300) or not np.any(row):
        raise ModelError(f"the frictional body's velocity {name!r} is not the derivative of a "
                         "position of the model (no combination q of the states has dq/dt = "
                         "v with no input entering it); friction needs the body's position to "
                         "tell where it sticks. Add the position as a state")
    # the position of a body is unique up to a constant when [A B] has full row rank
    if np.linalg.matrix_rank(M, tol=1e-10 * np.linalg.norm(M, 2)) < n:
        raise ModelError(f"the position of {name!r} is not unique (the model has states "
                         "that nothing drives); remove them (control.minreal)")
    return row


def _friction_reading(sys, A, Ball, friction):
    """``(controls, b_f, c_v, velocity name)`` of a plant with friction."""
    inputs = list(sys.input_labels)
    if friction.input is not None:
        if friction.input not in inputs:
            raise ModelError(f"Friction(input={friction.input!r}) is not an input of the "
                             f"plant; its inputs are {inputs}")
        col = inputs.index(friction.input)
        controls = [j for j in range(len(inputs)) if j != col]
        if not controls:
            raise ModelError("the plant's only input is the friction force; it needs at "
                             "least one control input as well")
        bf = Ball[:, col].copy()
        if friction.velocity is None:
            nonzero = np.flatnonzero(bf)
            if nonzero.size != 1:
                raise ModelError("name the frictional body's velocity: Friction(..., "
                                 "velocity='v1') (the friction input enters "
                                 f"{nonzero.size} state equations)")
            name = list(sys.state_labels)[int(nonzero[0])]
        else:
            name = friction.velocity
        return controls, bf, _velocity_row(sys, A, name), name
    # friction enters where the single input does (the paper's collocated chain)
    if Ball.shape[1] != 1:
        raise ModelError(f"the plant has {Ball.shape[1]} inputs: name the one that is the "
                         "friction force (Friction(..., input='Ff')) and the body's velocity")
    nonzero = np.flatnonzero(Ball[:, 0])
    if friction.velocity is None and nonzero.size != 1:
        raise NonCollocatedError(
            f"the input enters {nonzero.size} state equations, so it does not push one "
            "body; say where friction acts: add an input column that is the friction force "
            "on the body and name it with its velocity, Friction(static, coulomb, "
            "velocity='v1', input='Ff')")
    if friction.velocity is None:
        vel = int(nonzero[0])
        unit = np.zeros(A.shape[0])
        unit[vel] = 1.0
        if not any(np.array_equal(A[i], unit) and not Ball[i].any() for i in range(len(A))):
            name = list(sys.state_labels)[vel]
            raise ModelError(
                f"the input enters the state {name!r}, which is not the velocity of a body "
                "(no state is its position); name the frictional body and add an input "
                "column that is the friction force on it: Friction(static, coulomb, "
                "velocity='v1', input='Ff')")
    name = friction.velocity or list(sys.state_labels)[int(nonzero[0])]
    cv = _velocity_row(sys, A, name)
    bf = Ball[:, 0].copy()
    if abs(cv @ bf) == 0:
        raise NonCollocatedError(
            f"the input does not push the body of {name!r}; add an input column that is the "
            "friction force on that body and name it: Friction(..., velocity="
            f"{name!r}, input='Ff')")
    return [0], bf, cv, name


def general_plant(sys, friction=None):
    """Read any controllable continuous-time plant for rest-to-rest design.

    Parameters
    ----------
    sys : control.StateSpace or MassSpringChain
    friction : Friction, optional
        With ``velocity`` and ``input`` naming the body and the friction
        input (module notes); without names, friction acts where the single
        input does.  None or zero friction: every input is a control.

    Returns
    -------
    GeneralPlant

    Raises
    ------
    ModelError
        Not a continuous-time StateSpace; NaN/inf; a friction input or
        velocity that the plant does not have; a body without a position; a
        friction force that does not accelerate its body; a plant that is not
        controllable from its controls (the message names the eigenvalues).
    NonCollocatedError
        Friction without names on a plant whose single input does not push
        one body.

    Examples
    --------
    >>> import numpy as np, control as ct, ctrlfric as cf
    >>> sys = cf.mass_spring_chain([1.0, 2.0], 3.0)
    >>> plant = general_plant(sys, cf.Friction(1.0, 0.5))
    >>> plant.velocity_name, plant.gain, plant.position_row.tolist()
    ('v1', 1.0, [1.0, 0.0, 0.0, 0.0])
    """
    sys, A, Ball = checked_statespace(sys)
    if friction is not None and not isinstance(friction, Friction):
        raise ModelError(f"friction must be a ctrlfric.Friction or None, got {friction!r}")
    inputs = list(sys.input_labels)
    if friction is None or friction.is_zero:
        controls, bf, cv, cq, name = list(range(len(inputs))), None, None, None, None
        if friction is not None and friction.input is not None:  # a zero friction force
            controls = _friction_reading(sys, A, Ball, friction)[0]
    else:
        controls, bf, cv, name = _friction_reading(sys, A, Ball, friction)
        gain = float(cv @ bf)
        if not gain > 0:
            raise ModelError(f"the friction input must accelerate its body in the sense of "
                             f"its force (c_v . b_f = {gain:.3g} <= 0); check its sign and "
                             "that it acts on the body of the named velocity")
        cq = _position_row(A, Ball, cv, name)
    B = Ball[:, controls]
    lost = controllable(A, B)
    if lost:
        raise ModelError(f"the plant is not controllable from its controls "
                         f"{[inputs[j] for j in controls]}: the modes at {lost} cannot be "
                         f"moved (PBH test below {PBH_RTOL:g} of its size); remove them "
                         "(control.minreal) or add an input.  A mode the input moves only "
                         "weakly reads as low in a state basis that mixes very different "
                         "sizes: give the plant in its physical basis if it has one")
    return GeneralPlant(sys=sys, A=A, B=B, control_labels=[inputs[j] for j in controls],
                        control_columns=controls, friction_column=bf, velocity_row=cv,
                        position_row=cq, velocity_name=name)
