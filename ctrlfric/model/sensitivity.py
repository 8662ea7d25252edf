"""Sensitivity states for desensitized designs (paper Section 5, Eqs. 17-25).

For a parameter ``p`` of the plant ``xdot = A(p) x + B(p) (u - f_c)`` the
normalised (logarithmic) sensitivity ``s = p dx/dp = dx/dtheta`` with
``theta = log p`` obeys

    sdot = A s + A_theta x + B_theta (u - f_c)          (Eq. 18 generalised)

and the second-order one ``s2 = d^2 x / dtheta^2``

    s2dot = A s2 + 2 A_theta s + A_theta,theta x + B_theta,theta (u - f_c).

The augmented plant ``[x; s]`` is a :class:`control.StateSpace`; forcing the
sensitivities to zero at ``t_f`` makes the manoeuvre insensitive to ``p``.
Logarithmic sensitivities have the units of the states, so the LP scales them
like the states: raw sensitivities (``dx/dk ~ 1e-6`` m per N/m for
``k ~ 1e5``) would be "satisfied" by an absolute solver tolerance while doing
nothing.

The derivatives of ``A`` and ``B`` are taken by central differences in
``theta`` with step ``1e-4`` (second order: step ``1e-3``).  For the chain's
springs and dampers ``A`` is linear in ``p``, so the first derivative is exact
to round-off; for masses (``A ~ 1/m``) the error is about ``1e-8`` relative.

Each sensitivity block is written in coordinates ``[c; s_2 - c .. s_n - c]``
(and the same for rates) where ``c = sum_i m_i s_i / sum_i m_i`` is the
centre-of-mass sensitivity (state names ``xcm`` / ``vcm``) and the others are
the deformation sensitivities (names ``dx2/dlogp`` for ``d(x2 - x_cm)``).

Rigid-body redundancy (Eqs. 19-20): for a spring or damper parameter of a
floating chain, ``sum_i m_i s_i = 0`` at all times, so one sensitivity is a
combination of the others.  ``eliminate_rigid_body=True`` removes ``s_1`` with
Eq. (20) and gives the paper's reduced models (Eq. 24 for two masses, Eq. 25
for three).  Otherwise the full sensitivities are kept and the LP's final-state
rows carry the dependent row (the solver handles the consistent redundancy);
the minimum ``t_f`` is the same either way.
"""

from dataclasses import dataclass, field

import control as ct
import numpy as np

from ..exceptions import ModelError
from ..validation import renamed_keyword, required
from .chain import MassSpringChain
from .plant import chain_from_statespace, frictional_plant

__all__ = ["SensitivityModel", "augment_sensitivity"]

_STEP1, _STEP2 = 1e-4, 1e-3


@dataclass
class SensitivityModel:
    """A plant augmented with sensitivity states.

    Attributes
    ----------
    sys : control.StateSpace
        States ``[x; s_1; ...]``; sensitivity states are named
        ``d<state>/dlog<p>`` (second order ``d2<state>/dlog<p>2``).
    physical_states : int
        Number of leading physical states.
    parameters : list of str
    order : int
    blocks : list of (name, size)
        Sensitivity blocks in order; each block is ``[positions; velocities]``
        of equal halves.
    free_final : list of int
        States whose final value is not constrained: for a mass parameter the
        centre-of-mass position sensitivity is ``-m_j / sum(m)`` times the
        move of mass ``j`` (integrate Eq. 19 with the mass term), so no input
        can zero it: a heavier mass shifts the whole chain.  Only the
        vibration (the deformation sensitivities) is desensitized.

    Examples
    --------
    >>> import ctrlfric as cf
    >>> aug = cf.augment_sensitivity(cf.MassSpringChain([1, 1, 1], 1.0), ['k1', 'm2'])
    >>> aug.blocks, aug.free_final
    ([('k1', 6), ('m2', 6)], [12])
    """

    sys: ct.StateSpace
    physical_states: int
    parameters: list
    order: int
    blocks: list
    free_final: list = field(default_factory=list)
    #: sensitivity states never feed back into the plant: the LP condenses them
    condense = True

    @property
    def plant(self):
        """The augmented plant as a :class:`ctrlfric.model.plant.FrictionalPlant`."""
        return frictional_plant(self.sys, physical_states=self.physical_states)

    def state_scale(self, length, velocity):
        """Scale of every state: ``length`` for positions, ``velocity`` for rates."""
        half = self.physical_states // 2
        out = [np.full(half, length), np.full(half, velocity)]
        for _, size in self.blocks:
            out += [np.full(size // 2, length), np.full(size // 2, velocity)]
        return np.concatenate(out)

    def final_tolerance(self):
        """Final conditions are exact (no box): None."""
        return None

    def extend(self, state):
        """Physical state followed by zero sensitivities."""
        return np.r_[np.asarray(state, float), np.zeros(self.sys.nstates - self.physical_states)]


def _matrices_of(model, name, factor):
    """(A, B) of the model with parameter ``name`` multiplied by ``factor``."""
    if isinstance(model, MassSpringChain):
        A, B = model.scaled(name, factor).matrices()
        return A, B.ravel()
    sys = model(factor)
    return np.asarray(sys.A, float), np.asarray(sys.B, float).ravel()


def _log_derivatives(model, name):
    """A_theta, B_theta, A_theta_theta, B_theta_theta by central differences."""
    h1, h2 = _STEP1, _STEP2
    Ap, Bp = _matrices_of(model, name, np.exp(h1))
    Am, Bm = _matrices_of(model, name, np.exp(-h1))
    A1, B1 = (Ap - Am) / (2 * h1), (Bp - Bm) / (2 * h1)
    A0, B0 = _matrices_of(model, name, 1.0)
    Ap2, Bp2 = _matrices_of(model, name, np.exp(h2))
    Am2, Bm2 = _matrices_of(model, name, np.exp(-h2))
    A2, B2 = (Ap2 - 2 * A0 + Am2) / h2 ** 2, (Bp2 - 2 * B0 + Bm2) / h2 ** 2
    return A0, B0, A1, B1, A2, B2


def _reduction(chain):
    """T with s = T r, r = (s_2..s_n) per half (Eq. 20), and the row selector."""
    n = chain.nmasses
    m = chain.masses
    T1 = np.vstack([-m[1:] / m[0], np.eye(n - 1)])
    zero = np.zeros_like(T1)
    T = np.block([[T1, zero], [zero, T1]])
    keep = np.r_[np.arange(1, n), n + np.arange(1, n)]
    return T, keep


def augment_sensitivity(sys=None, parameters=None, order=1, eliminate_rigid_body=None, *,
                        model=None):
    """Augment a plant with normalised sensitivity states, the paper's equations (17)-(25).

    Parameters
    ----------
    sys : MassSpringChain, control.StateSpace of a chain, or callable
        A chain (parameters by name: ``k`` scales every spring, ``k2`` one
        spring, ``m1`` one mass, ``c1`` one damper, ``m`` / ``c`` all), or a
        callable ``factor -> control.StateSpace`` giving the plant with its
        uncertain parameter multiplied by ``factor`` (one parameter).
    parameters : str or list of str
        Parameter names (for a callable: one label).
    order : {1, 2}
        2 adds the second-order sensitivities ``d^2 x / dlog(p)^2`` for a
        wider insensitive band.
    eliminate_rigid_body : bool or None
        Remove the redundant rigid-body sensitivity with Eq. (20) (spring
        and damper parameters of chains only); gives Eqs. (24)-(25).  None
        (default) eliminates wherever that is valid: the LP is smaller.
    model : optional
        The old name of ``sys`` (deprecated).

    Returns
    -------
    SensitivityModel

    Raises
    ------
    ModelError
        Unknown parameter, bad order, or elimination where it is invalid.

    Examples
    --------
    >>> import ctrlfric as cf
    >>> aug = cf.augment_sensitivity(cf.MassSpringChain([80, 100], 1e5), 'k')
    >>> aug.sys.state_labels
    ['x1', 'x2', 'v1', 'v2', 'dx2/dlogk', 'dv2/dlogk']
    """
    model = required(renamed_keyword(sys, model, "sys", "model", "augment_sensitivity"), "sys",
                     "augment_sensitivity")
    parameters = required(parameters, "parameters", "augment_sensitivity")
    if isinstance(parameters, str):
        parameters = [p.strip() for p in parameters.split(",") if p.strip()]
    parameters = list(parameters)
    if not parameters:
        raise ModelError("give at least one parameter to desensitize against")
    if order not in (1, 2):
        raise ModelError(f"order must be 1 or 2, got {order!r}")
    if isinstance(model, ct.StateSpace):
        model = chain_from_statespace(model)
    if isinstance(model, MassSpringChain):
        names = model.parameter_names()
        for p in parameters:
            if p not in names:
                raise ModelError(f"unknown parameter {p!r}; use one of {names}")
        labels = model.state_names()
    elif callable(model):
        if len(parameters) != 1:
            raise ModelError("a callable model takes exactly one parameter label")
        labels = list(model(1.0).state_labels)
    else:
        raise ModelError("model must be a MassSpringChain, a chain StateSpace or a callable")
    valid = isinstance(model, MassSpringChain) and not any(p[0] == "m" for p in parameters)
    if eliminate_rigid_body is None:
        eliminate_rigid_body = valid
    if eliminate_rigid_body:
        if not valid:
            raise ModelError("eliminate_rigid_body applies to spring and damper parameters "
                             "of a MassSpringChain (a mass parameter moves the centre of mass)")
        T, keep = _reduction(model)
    A0, B0 = _matrices_of(model, parameters[0], 1.0)
    nx = A0.shape[0]
    names_out, blocks = [], []
    rows = [(p, *_log_derivatives(model, p)[2:]) for p in parameters]
    # assemble: state order [x, s(p1), s(p2), ..., s2(p1), ...]
    nblk = len(parameters) * order
    size = nx if not eliminate_rigid_body else T.shape[1]
    Ntot = nx + nblk * size
    A = np.zeros((Ntot, Ntot))
    B = np.zeros(Ntot)
    A[:nx, :nx] = A0
    B[:nx] = B0

    if eliminate_rigid_body:
        P = np.eye(nx)[keep]
    elif not isinstance(model, MassSpringChain):  # a callable's states are kept as they are
        P = T = np.eye(nx)
    else:  # y = [c; s_2 - c ..] per half, c the mass-weighted mean (Eq. 19)
        n = nx // 2
        w = model.masses / model.masses.sum()
        Ti = np.eye(n) - w[None, :]  # s_i - c: deformation about the centre of mass
        Ti[0] = w                    # c: centre-of-mass sensitivity
        P = np.block([[Ti, np.zeros((n, n))], [np.zeros((n, n)), Ti]])
        T = np.linalg.inv(P)

    def put(i, coupling_to_x, coupling_to_s1, Bblk, s1_index=None):
        r0 = nx + i * size
        A[r0:r0 + size, r0:r0 + size] = P @ A0 @ T
        A[r0:r0 + size, :nx] = P @ coupling_to_x
        if coupling_to_s1 is not None:
            c0 = nx + s1_index * size
            A[r0:r0 + size, c0:c0 + size] = P @ coupling_to_s1 @ T
        B[r0:r0 + size] = P @ Bblk

    state_idx = np.arange(nx) if not eliminate_rigid_body else keep
    free = []

    def block_names(prefix, p, suffix):
        out = [f"{prefix}{labels[j]}/dlog{p}{suffix}" for j in state_idx]
        if not eliminate_rigid_body and isinstance(model, MassSpringChain) and nx > 2:
            out[0] = f"{prefix}xcm/dlog{p}{suffix}"
            out[nx // 2] = f"{prefix}vcm/dlog{p}{suffix}"
        return out

    for i, (p, A1, B1, _, _) in enumerate(rows):
        put(i, A1, None, B1)
        names_out += block_names("d", p, "")
        blocks.append((p, size))
        if p[0] == "m" and not eliminate_rigid_body:
            free.append(nx + i * size)  # centre-of-mass position: fixed by the move
    if order == 2:
        for i, (_, A1, _B1, A2, B2) in enumerate(rows):
            put(len(rows) + i, A2, 2 * A1, B2, s1_index=i)
            names_out += block_names("d2", p, "2")
            blocks.append((p + "''", size))
            if p[0] == "m" and not eliminate_rigid_body:
                free.append(nx + (len(rows) + i) * size)
    phys_out = [f"x{i + 1}" for i in range(nx // 2)]
    Cout = np.hstack([np.eye(nx // 2), np.zeros((nx // 2, Ntot - nx // 2))])
    sys = ct.ss(A, B[:, None], Cout, np.zeros((nx // 2, 1)), states=labels + names_out,
                inputs=["u"], outputs=phys_out)
    return SensitivityModel(sys=sys, physical_states=nx, parameters=parameters, order=order,
                            blocks=blocks, free_final=free)
