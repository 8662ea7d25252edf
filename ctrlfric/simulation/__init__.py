"""The independent side: the stick-slip simulator of Eqs. (2)-(3), residual energies,
and the verification every design passes.  Stands on :mod:`ctrlfric.model` only,
never on the LP engine."""
