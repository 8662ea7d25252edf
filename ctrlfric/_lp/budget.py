"""One budget of LP solves and wall time for a whole design (and for ``refine``).

A design spends its LPs and seconds across the minimum-time search, every cut
round, the retry with the body kept sliding and the vertex re-solve: one
:class:`Budget` holds both counts, so a refusal names the real totals
(``design.max_lp_solves``, ``design.max_seconds``).  Running out is an
exception of its own type, :class:`OutOfSolves` or :class:`OutOfTime`, which
the search lets through instead of treating it as an answer of the LP; both
are the package's :class:`~ctrlfric.InfeasibleError` and
:class:`~ctrlfric.SolverError` for the user.
"""

import time

from ..exceptions import InfeasibleError, SolverError

__all__ = ["Budget", "OutOfSolves", "OutOfTime"]

#: HiGHS is given at least this many seconds, also when the deadline is nearer
MIN_TIME_LIMIT = 1.0


class OutOfSolves(InfeasibleError):
    """The budget of LP solves is spent."""


class OutOfTime(SolverError):
    """The wall-time budget is spent."""


#: the time-limit advice of the paper engine's searches
PAPER_ADVICE = ("the LP solver is struggling with this plant: try solver='highs' or a "
                "different num_samples")


class Budget:
    """LP solves and seconds left, from a start time.

    Parameters
    ----------
    max_solves : int or None
        LPs allowed in all (None: no limit).
    seconds : float or None
        Wall time allowed from ``start`` (None: no limit).
    start : float, optional
        ``time.perf_counter()`` value the seconds count from (default: now).
    what : str, optional
        What spends it, for the messages.
    advice : str, optional
        What the time-limit message tells the user to try (default: the paper
        engine's solvers and ``num_samples``).

    Examples
    --------
    >>> budget = Budget(2, None)
    >>> budget.spend(); budget.spend(); budget.used
    2
    >>> try:
    ...     budget.spend()
    ... except OutOfSolves as err:
    ...     print(str(err).split(";")[0])
    the minimum-time search used its budget of 2 LPs without converging
    """

    def __init__(self, max_solves, seconds, start=None, what="the minimum-time search",
                 advice=PAPER_ADVICE):
        self.max_solves = max_solves
        self.advice = advice
        self.seconds = None if seconds is None else float(seconds)
        self.start = time.perf_counter() if start is None else float(start)
        self.what = what
        #: LPs spent so far
        self.used = 0

    @property
    def elapsed(self):
        """Seconds since the start."""
        return time.perf_counter() - self.start

    @property
    def solves_left(self):
        """LPs left (None: no limit)."""
        return None if self.max_solves is None else self.max_solves - self.used

    def exhausted(self):
        """No LP is left to spend."""
        return self.max_solves is not None and self.used >= self.max_solves

    def expired(self):
        """The wall time is spent."""
        return self.seconds is not None and self.elapsed > self.seconds

    def seconds_left(self):
        """Seconds before the deadline (may be negative), or None."""
        return None if self.seconds is None else self.seconds - self.elapsed

    def deadline(self):
        """The ``time.perf_counter()`` value at which the wall time is spent, or None."""
        return None if self.seconds is None else self.start + self.seconds

    def time_limit(self):
        """The time limit of the next solver call (at least ``MIN_TIME_LIMIT``), or None."""
        left = self.seconds_left()
        return None if left is None else max(MIN_TIME_LIMIT, left)

    def check_time(self):
        """Raise :class:`OutOfTime` when the wall time is spent."""
        if self.expired():
            raise OutOfTime(f"{self.what} stopped at its time limit of {self.seconds:g} s "
                            f"after {self.used} LPs (ctrlfric.config 'design.max_seconds'); "
                            f"{self.advice}")

    def spend(self):
        """Count one LP; raise :class:`OutOfSolves` or :class:`OutOfTime` instead when
        either is spent."""
        if self.exhausted():
            raise OutOfSolves(f"{self.what} used its budget of {self.max_solves} LPs without "
                              "converging; raise max_lp_solves or loosen tf_rtol")
        self.check_time()
        self.used += 1

    def record(self):
        """Count one LP that is solved whatever the budget says (the vertex re-solve of a
        design already found)."""
        self.used += 1
