"""The private LP engine behind :func:`ctrlfric.design_rest_to_rest`: the sampled LP
of Eqs. (4)-(16) in its banded and condensed forms, the cut rows between samples,
the solver backends and the minimum-time search.  Only :mod:`ctrlfric.design` uses
it (and :mod:`ctrlfric.refine` its budget); its layout may change between releases
(the developer page describes it)."""
