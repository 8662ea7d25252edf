"""Small argument checks shared by the public functions."""

import numbers

import numpy as np

from .exceptions import CtrlfricError, warn_caller

__all__ = []


def finite_array(value, name, *, shape=None, ndim=None, error=CtrlfricError):
    """Return ``value`` as a float array, refusing NaN, inf and bad shapes."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as err:
        raise error(f"{name} must be numeric, got {value!r}") from err
    if ndim is not None and arr.ndim != ndim:
        raise error(f"{name} must be {ndim}-dimensional, got shape {arr.shape}")
    if shape is not None and arr.shape != tuple(shape):
        raise error(f"{name} must have shape {tuple(shape)}, got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise error(f"{name} contains NaN or inf: {arr!r}; give finite values")
    return arr


def finite_scalar(value, name, *, positive=False, nonnegative=False):
    """Return ``value`` as a finite float with an optional sign check."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real | np.number):
        arr = np.asarray(value)
        if arr.shape != () or not np.issubdtype(arr.dtype, np.number):
            raise CtrlfricError(f"{name} must be a real number, got {value!r}")
    x = float(value)
    if not np.isfinite(x):
        raise CtrlfricError(f"{name} must be finite, got {x}")
    if positive and x <= 0:
        raise CtrlfricError(f"{name} must be positive, got {x}")
    if nonnegative and x < 0:
        raise CtrlfricError(f"{name} must be nonnegative, got {x}")
    return x


def state_vector(value, nstates, name):
    """Return a state vector of length ``nstates``; a scalar 0 means rest at 0."""
    if np.isscalar(value) and float(value) == 0.0:
        return np.zeros(nstates)
    arr = finite_array(value, name).ravel()
    if arr.size != nstates:
        raise CtrlfricError(f"{name} must have {nstates} entries (one per state), "
                            f"got {arr.size}")
    return arr


def sample_count(value, name="num_samples"):
    """Return an integer sample count >= 2."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral | np.integer):
        if not (isinstance(value, float) and value.is_integer()):
            raise CtrlfricError(f"{name} must be an integer, got {value!r}")
    n = int(value)
    if n < 2:
        raise CtrlfricError(f"{name} must be at least 2, got {n}")
    return n


def flag(value, name):
    """Return ``value`` if it is a bool (numpy bools included)."""
    if not isinstance(value, bool | np.bool_):
        raise CtrlfricError(f"{name} must be True or False, got {value!r}")
    return bool(value)


def parameter_names(value, name="desensitize"):
    """Parameter names from a comma-separated string or a list of strings (None: none)."""
    if value is None:
        return None
    if isinstance(value, str):
        names = [p.strip() for p in value.split(",") if p.strip()]
    elif isinstance(value, list | tuple) and all(isinstance(p, str) for p in value):
        names = [p.strip() for p in value if p.strip()]
    else:
        raise CtrlfricError(f"{name} must be a parameter name such as 'k' or 'm2', or a list "
                            f"of them, got {value!r}")
    if not names:
        raise CtrlfricError(f"{name} is empty; give a parameter name such as 'k' "
                            "(every spring), 'k1', 'm2' or 'c1', or None")
    return names


def renamed_keyword(value, old_value, name, old_name, function):
    """A keyword renamed to python-control's spelling, its old name kept for a release.

    Returns ``old_value`` (with a :class:`DeprecationWarning`) when only the old name
    was given, else ``value``; both given is a ``TypeError``.

    Examples
    --------
    >>> import warnings
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     renamed_keyword(None, 3.0, "umax", "force", "rigid_body_pulse")
    3.0
    >>> str(caught[0].message)
    "rigid_body_pulse: 'force' is now called 'umax'; the old name goes in the next release"
    """
    if old_value is None:
        return value
    if value is not None:
        raise TypeError(f"{function}: give {name} (or its old name {old_name}), not both")
    warn_caller(f"{function}: {old_name!r} is now called {name!r}; the old name goes in "
                "the next release", DeprecationWarning)
    return old_value


def required(value, name, function):
    """``value``, or a ``TypeError`` naming the missing argument (for arguments that
    became optional only so that their old names could be given instead)."""
    if value is None:
        raise TypeError(f"{function}() missing required argument {name!r}")
    return value


def keyword_alias(value, alias, name, alias_name, default=None):
    """One keyword under two names (python-control's ``x0`` / ``initial_state``).

    Returns ``alias`` when it is given, else ``value``; both given (``value``
    not None and not its ``default``) is a ``TypeError``, as in python-control.
    """
    if alias is None:
        return value
    if value is not None and not (default is not None and np.isscalar(value)
                                  and value == default):
        raise TypeError(f"give {name} or its alias {alias_name}, not both")
    return alias
