"""Rigid-body pulse-width baseline (paper Eq. 26)."""

import numpy as np

from .exceptions import CtrlfricError
from .pulses import PulseSequence
from .validation import finite_scalar, renamed_keyword, required

__all__ = ["rigid_body_pulse"]


def rigid_body_pulse(distance, mass, friction=None, umax=None, *, coulomb=None, force=None):
    """Single pulse that moves a rigid body by ``distance`` against friction (Eq. 26).

    The body (total mass ``M``) is pushed with ``f_p`` for

        t_p = sqrt(2 d M f_c / (f_p (f_p - f_c)))

    and then coasts to rest under Coulomb friction, stopping at
    ``t_stop = t_p f_p / f_c``.  The flexible plant is ignored, which is why
    this baseline leaves residual vibration (Figure 16).

    Parameters
    ----------
    distance : float
        Move ``d`` in m (positive; a negative move gives a negative pulse).
    mass : float
        Total mass ``M = m_1 + ... + m_n`` in kg.
    friction : Friction or float
        The friction on the body; only its Coulomb part ``f_c`` enters Eq. (26)
        (a number is taken as ``f_c`` in N, positive).
    umax : float
        Pulse force ``f_p`` in N, larger than ``f_c``.
    coulomb, force : float, optional
        The old names of ``friction`` and ``umax`` (deprecated).

    Returns
    -------
    PulseSequence
        Breakpoints ``[0, t_p, t_stop]``, amplitudes ``[f_p, 0]``: its
        ``durations[0]`` is the pulse width and ``tf`` the stop time.

    Raises
    ------
    CtrlfricError
        Nonpositive mass or friction, ``umax <= f_c``, zero distance.

    Examples
    --------
    >>> import ctrlfric as cf
    >>> p = cf.rigid_body_pulse(0.001, 180.0, cf.Friction(137.0, 111.0), umax=500.0)
    >>> round(float(p.durations[0]), 6), round(p.tf, 6)
    (0.014334, 0.064565)
    """
    d = finite_scalar(distance, "distance")
    M = finite_scalar(mass, "mass", positive=True)
    friction = required(renamed_keyword(friction, coulomb, "friction", "coulomb",
                                        "rigid_body_pulse"), "friction", "rigid_body_pulse")
    umax = required(renamed_keyword(umax, force, "umax", "force", "rigid_body_pulse"), "umax",
                    "rigid_body_pulse")
    fc = finite_scalar(getattr(friction, "coulomb", friction), "friction (Coulomb)",
                       positive=True)
    fp = finite_scalar(umax, "umax", positive=True)
    if d == 0:
        raise CtrlfricError("distance must be nonzero")
    if fp <= fc:
        raise CtrlfricError(f"the pulse force ({fp:g}) must exceed the Coulomb friction "
                            f"({fc:g}) or the body never moves")
    width = float(np.sqrt(2 * abs(d) * M * fc / (fp * (fp - fc))))
    stop = width * fp / fc
    return PulseSequence([0.0, width, stop], [np.sign(d) * fp, 0.0])
