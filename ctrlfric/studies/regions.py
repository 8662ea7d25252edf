"""The regions of positive-pulse designs (paper Section 4, Figure 10)."""

from ..pulses import COMPENSATION

__all__ = ["classify_region", "REGIONS"]

REGIONS = ("I", "II", "III")


def classify_region(result):
    """Region of a positive-pulse design as Section 4 defines them.

    ``'I'``: the body sticks and static friction alone holds it (two positive
    pulses, no compensation); ``'II'``: the body sticks and the spring force
    must be compensated to keep it stuck; ``'III'``: the velocity stays
    positive throughout (no stiction).

    Parameters
    ----------
    result : DesignResult

    Returns
    -------
    str

    Examples
    --------
    >>> import ctrlfric as cf
    >>> ex = cf.paper.two_mass_example()
    >>> res = cf.design_rest_to_rest(ex.sys, cf.rigid_translation(ex.sys, 0.001), umax=500,
    ...                              friction=ex.friction, positive=True, num_samples=100)
    >>> cf.classify_region(res)
    'I'
    """
    if not result.stuck.any():
        return "III"
    if any(seg.kind == COMPENSATION for seg in result.pulses.segments()):
        return "II"
    return "I"
