"""Static and Coulomb friction (paper Eq. 2)."""

from dataclasses import dataclass

from ..exceptions import ModelError
from ..validation import finite_scalar

__all__ = ["Friction"]


@dataclass(frozen=True)
class Friction:
    """Static and Coulomb friction on the actuated mass, the paper's equation (2).

    Parameters
    ----------
    static : float
        Static (breakaway) friction force ``f_s`` in N.
    coulomb : float
        Coulomb (sliding) friction force ``f_c`` in N, ``0 <= f_c <= f_s``.

    Raises
    ------
    ModelError
        Negative or non-finite forces, or ``static < coulomb``.

    Examples
    --------
    >>> import ctrlfric as cf
    >>> cf.Friction(static=137, coulomb=111)
    Friction(static=137.0, coulomb=111.0)
    >>> cf.Friction(static=100, coulomb=111)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ctrlfric.exceptions.ModelError: static friction (100.0) must be at least the Coulomb ...
    """

    static: float
    coulomb: float

    def __post_init__(self):
        try:
            static = finite_scalar(self.static, "static friction", nonnegative=True)
            coulomb = finite_scalar(self.coulomb, "Coulomb friction", nonnegative=True)
        except ValueError as err:
            raise ModelError(str(err)) from None
        if static < coulomb:
            raise ModelError(f"static friction ({static}) must be at least the "
                             f"Coulomb friction ({coulomb})")
        object.__setattr__(self, "static", static)
        object.__setattr__(self, "coulomb", coulomb)

    @property
    def is_zero(self):
        """True when both friction forces vanish."""
        return self.static == 0.0 and self.coulomb == 0.0

    @classmethod
    def none(cls):
        """Return a frictionless :class:`Friction`."""
        return cls(0.0, 0.0)
