"""Exception and warning types raised by ctrlfric.

Every error ctrlfric raises on bad input derives from :class:`CtrlfricError`,
which itself subclasses :class:`ValueError`, so ``except ValueError`` keeps
working for code written against python-control.
"""

__all__ = [
    "CtrlfricError",
    "ModelError",
    "NonCollocatedError",
    "InfeasibleError",
    "SolverError",
    "VerificationWarning",
]


class CtrlfricError(ValueError):
    """Base class of every error raised by ctrlfric for bad input.

    Examples
    --------
    >>> import ctrlfric as cf
    >>> try:
    ...     cf.Friction(static=1, coulomb=2)
    ... except cf.CtrlfricError as err:
    ...     print(type(err).__name__)
    ModelError
    """


class ModelError(CtrlfricError):
    """The plant, friction or parameter description is not usable."""


class NonCollocatedError(ModelError):
    """Friction does not act on the mass that the single input pushes.

    The paper (Section 2) explains why: a non-collocated problem needs a
    switch of models as a function of stiction, which a linear program cannot
    express.
    """


class InfeasibleError(CtrlfricError):
    """A well-posed request has no solution in the range that was searched."""


class SolverError(CtrlfricError):
    """The LP solver failed in a way that a change of settings may fix."""


class VerificationWarning(UserWarning):
    """A design failed its independent verification (``success`` is False)."""
