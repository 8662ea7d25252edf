"""Residual vibration energy (paper Section 5, Figure 12)."""


from ..exceptions import ModelError
from ..model.plant import frictional_plant
from ..validation import renamed_keyword, required, state_vector

__all__ = ["residual_energy"]


def residual_energy(sys=None, state=None, final_state=None, *, model=None, target=None):
    """Kinetic plus spring potential energy of ``state`` about ``final_state``.

    ``E = 1/2 (v - v_t)' M (v - v_t) + 1/2 (q - q_t)' K (q - q_t)``.  For a
    rigid translation of a floating chain (``K q_t = 0``) the potential term is
    the energy stored in the springs, as in the paper's Figure 12.

    Parameters
    ----------
    sys : MassSpringChain or control.StateSpace
        The plant; a StateSpace must have the mechanical layout ``[q; qdot]``
        with a diagonal mass matrix so that M and K can be recovered.
    state, final_state : array_like
        States ``[q; qdot]`` (length ``2 n``).
    model, target : optional
        The old names of ``sys`` and ``final_state`` (deprecated).

    Returns
    -------
    float
        Energy in J.

    Raises
    ------
    ModelError
        The mass and stiffness matrices cannot be recovered from ``sys``.

    Examples
    --------
    >>> import ctrlfric as cf
    >>> chain = cf.MassSpringChain([1.0, 2.0], 4.0)
    >>> cf.residual_energy(chain, [0.1, 0.0, 0.0, 1.0], [0, 0, 0, 0])  # 0.5*2*1 + 0.5*4*0.01
    1.02
    """
    sys = required(renamed_keyword(sys, model, "sys", "model", "residual_energy"), "sys",
                   "residual_energy")
    final_state = required(renamed_keyword(final_state, target, "final_state", "target",
                                           "residual_energy"), "final_state", "residual_energy")
    state = required(state, "state", "residual_energy")
    plant = frictional_plant(sys)
    if plant.M is None:
        raise ModelError("residual_energy needs a mechanical plant with states [q; qdot] "
                         "and a diagonal mass matrix (e.g. cf.mass_spring_chain)")
    x = state_vector(state, plant.nstates, "state")
    xt = state_vector(final_state, plant.nstates, "final_state")
    return plant.energy(x, xt)
