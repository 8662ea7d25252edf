"""Equivalent control during stiction (paper Section 3, Eq. 15)."""


import numpy as np

from ..exceptions import CtrlfricError, warn_caller
from .friction import Friction

__all__ = ["equivalent_control", "stuck_intervals"]


def stuck_intervals(frictional_velocity, velocity_floor, tolerance):
    """Mask of sample intervals on which the LP holds the body at ``eps``.

    Interval ``k`` (between samples ``k`` and ``k + 1``) is stuck when the LP
    velocity at both ends is at most ``velocity_floor + tolerance``: the
    velocity constraint of Eq. (10) is active and the body only creeps at
    ``eps``.  The first interval, where the body breaks away (Eq. 11), and the
    intervals ending at the final rest are judged the same way.

    The *arrival* interval, at whose end the body first reaches ``eps``, is
    returned separately: the LP spends part of it sliding and part of it
    holding the body, a mix that the sampled model cannot split.

    Parameters
    ----------
    frictional_velocity : ndarray, shape (N + 1,)
        LP velocity of the frictional body at the samples.
    velocity_floor, tolerance : float

    Returns
    -------
    stuck, arriving : ndarray of bool, shape (N,)

    Examples
    --------
    >>> import numpy as np, ctrlfric as cf
    >>> stuck, arriving = cf.stuck_intervals(np.array([0, 2, 1e-6, 1e-6, 3]), 1e-6, 1e-9)
    >>> stuck.tolist(), arriving.tolist()
    ([False, False, True, False], [False, True, False, False])
    """
    v = np.asarray(frictional_velocity, dtype=float)
    low = v <= velocity_floor + tolerance
    return low[:-1] & low[1:], ~low[:-1] & low[1:]


def _friction_forces(friction, coulomb, static):
    """``(f_s, f_c)`` of a :class:`~ctrlfric.Friction`, or of the old ``static, coulomb``
    numbers (with a :class:`DeprecationWarning`)."""
    if isinstance(friction, Friction):
        if coulomb is not None or static is not None:
            raise TypeError("equivalent_control: give friction=cf.Friction(static, coulomb) "
                            "or the old static and coulomb numbers, not both")
        return friction.static, friction.coulomb
    if friction is not None and static is not None:
        raise TypeError("equivalent_control: static friction given twice")
    static = friction if static is None else static
    if static is None or coulomb is None:
        raise TypeError("equivalent_control() needs friction=cf.Friction(static, coulomb)")
    warn_caller("equivalent_control: give friction=cf.Friction(static, coulomb) instead of "
                "the static and coulomb numbers; they go in the next release",
                DeprecationWarning)
    return float(static), float(coulomb)


def equivalent_control(inputs, stuck, friction=None, coulomb=None, arriving=None,
                       spring_force=None, hold_margin=1e-3, spring_peak=None,
                       keep_holding=False, spring_range=None, *, static=None):
    """Equivalent input during stiction, the paper's equation (15), for the positive direction.

    While the body is stuck Coulomb friction does not act, so it is removed
    from the LP input, and where the remaining force needed to stay stuck lies
    within the stiction band the input is switched off::

        u_eq,k = 0           if stuck and f_c - f_s < u_k < f_c + f_s
        u_eq,k = u_k - f_c   if stuck otherwise
        u_eq,k = u_k         while sliding

    In an arrival interval (the body comes to rest during it) an input inside
    the stiction band is switched off too: friction alone stops the body and
    holds it; other arrival inputs are kept.

    Parameters
    ----------
    inputs : ndarray, shape (N,)
        LP input samples.
    stuck : ndarray of bool, shape (N,)
        Stuck intervals (:func:`stuck_intervals`).
    friction : Friction
        Static and Coulomb friction ``f_s``, ``f_c`` on the body.
    coulomb, static : float, optional
        The old form ``equivalent_control(inputs, stuck, static, coulomb)``
        (deprecated): ``f_s`` in place of ``friction`` and ``f_c``.
    arriving : ndarray of bool, shape (N,), optional
        Arrival intervals (:func:`stuck_intervals`).
    spring_force : ndarray, shape (N + 1,), optional
        Force of the springs and dampers on the frictional body at the
        samples (``u_s`` of Eq. 3 without the input).  When given, the input
        is switched off only where static friction holds the body against
        it with a margin at *both* ends of the interval,
        ``|spring_force| <= (1 - hold_margin) f_s``: the paper warns that
        switching off near the bound lets the body move (Section 3).
    hold_margin : float, optional
        Relative margin of that test (default 1e-3).
    spring_peak : ndarray, shape (N,), optional
        Largest ``|spring_force|`` within each interval (between the samples
        too); when given, the margin test uses it: the spring force may pass
        ``f_s`` between two samples where it is held at both.
    keep_holding : bool, optional
        Keep the LP input itself on a stuck interval where it holds the body,
        ``|u_k + spring| <= (1 - hold_margin) f_s`` at both ends and over
        ``spring_range`` when given (needs ``spring_force``), and on arrival
        intervals: the applied input then changes only where the LP input
        does, so a slew rate the LP input meets (:class:`ctrlfric.SlewRate`)
        holds on it too.  Eq. (15) switches the input off instead, a jump
        of up to ``f_s``.  Default False.
    spring_range : (ndarray, ndarray), shapes (N,), optional
        Smallest and largest signed spring force within each interval, for
        ``keep_holding`` (``|u_k + s|`` is largest at one of them).

    Returns
    -------
    ndarray, shape (N,)

    Examples
    --------
    >>> import numpy as np, ctrlfric as cf
    >>> cf.equivalent_control(np.array([500., 100., 300., -500.]),
    ...                       np.array([False, True, True, False]), cf.Friction(137, 111))
    array([ 500.,    0.,  189., -500.])

    Held by the spring force ``-90 N``, the LP input ``100 N`` leaves ``10 N``
    on the body, well inside ``f_s``: with ``keep_holding`` it stays on:

    >>> cf.equivalent_control(np.array([500., 100., 300., -500.]),
    ...                       np.array([False, True, True, False]), cf.Friction(137, 111),
    ...                       spring_force=np.array([0., -90., -90., -90., 0.]),
    ...                       keep_holding=True)
    array([ 500.,  100.,  189., -500.])
    """
    static, coulomb = _friction_forces(friction, coulomb, static)
    raw = np.asarray(inputs, dtype=float)
    u = raw.copy()
    stuck = np.asarray(stuck, dtype=bool)
    u[stuck] -= coulomb
    in_band = stuck & (np.abs(u) < static)
    if spring_force is not None:
        f = np.abs(np.asarray(spring_force, dtype=float))
        peak = np.maximum(f[:-1], f[1:])
        if spring_peak is not None:
            peak = np.maximum(peak, np.abs(np.asarray(spring_peak, dtype=float)))
        in_band &= peak <= (1.0 - hold_margin) * static
    u[in_band] = 0.0
    if keep_holding:
        if spring_force is None:
            raise CtrlfricError("keep_holding needs spring_force: the force on the body "
                                "decides whether the LP input holds it")
        signed = np.asarray(spring_force, dtype=float)
        net = np.maximum(np.abs(raw + signed[:-1]), np.abs(raw + signed[1:]))
        if spring_range is not None:
            for extreme in spring_range:
                net = np.maximum(net, np.abs(raw + np.asarray(extreme, dtype=float)))
        holds = stuck & (net <= (1.0 - hold_margin) * static)
        u[holds] = raw[holds]
        return u  # arrival inputs kept: the LP input slows the body as the LP modelled
    if arriving is not None:
        arriving = np.asarray(arriving, dtype=bool) & ~stuck
        u[arriving & (np.abs(u - coulomb) < static)] = 0.0
    return u
