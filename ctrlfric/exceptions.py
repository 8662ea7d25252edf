"""Exception and warning types raised by ctrlfric.

Every error ctrlfric raises on bad input derives from :class:`CtrlfricError`,
which itself subclasses :class:`ValueError`, so ``except ValueError`` keeps
working for code written against python-control.
"""

import os
import sys
import warnings

__all__ = [
    "warn_caller",
    "CtrlfricError",
    "ModelError",
    "NonCollocatedError",
    "InfeasibleError",
    "SolverError",
    "VerificationError",
    "VerificationWarning",
    "SamplingWarning",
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


class VerificationError(CtrlfricError):
    """A design was found but its verification would not end in reasonable time.

    Its stick-slip simulation would take more than ``simulate.max_substeps``
    sub-steps (an input held for thousands of periods of a mode that the
    grid does not resolve).  The message names the ``num_samples`` that
    resolves the mode.
    """


class VerificationWarning(UserWarning):
    """A design failed its independent verification (``success`` is False)."""


class SamplingWarning(UserWarning):
    """The sample interval is too long to shape the plant's fastest mode.

    The design is still verified (the frictional velocity is checked and kept
    positive between samples), but the sampled input cannot act on that mode
    within one period; the message names the mode and the ``num_samples``
    that would resolve it.

    Examples
    --------
    >>> import warnings, ctrlfric as cf
    >>> sys = cf.mass_spring_chain([1.0, 0.01], 1e4)  # a 160 Hz mode
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     res = cf.design_rest_to_rest(sys, [1, 1, 0, 0], umax=10, num_samples=20)
    >>> any(issubclass(w.category, cf.SamplingWarning) for w in caught)
    True
    """


#: the package's folder: frames in it are ctrlfric's, not the user's
_PACKAGE_DIR = os.path.dirname(os.path.abspath(__file__)) + os.sep


def warn_caller(message, category):
    """Warn at the user's call: the first frame outside ctrlfric (however deep inside the
    package the warning arises), so that warning filters and their once-per-location
    rule see the user's line.

    Examples
    --------
    >>> import warnings
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     warn_caller("careful", UserWarning)
    >>> caught[0].filename.startswith(_PACKAGE_DIR)
    False
    """
    frame, level = sys._getframe(1), 2
    while frame is not None and os.path.abspath(frame.f_code.co_filename).startswith(
            _PACKAGE_DIR):
        frame, level = frame.f_back, level + 1
    warnings.warn(message, category, stacklevel=level)
