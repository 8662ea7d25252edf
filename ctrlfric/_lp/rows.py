"""The catalogue of the sampled LP's row kinds, each defined once for both LP forms.

Scaled coordinates throughout: states ``z = x / D`` (``D`` the state scale),
inputs ``w = u / max|u|``.  A row kind says what it constrains; the banded
form (``ctrlfric._lp.sampled.RestToRestLP.build``) and the condensed form
(``ctrlfric._lp.condensed.CondensedLP``) only translate it into their
variables:

* :func:`input_bounds`: the input box of Eq. (13) or (16) and the breakaway
  of Eq. (11) on the first input;
* :func:`sample_rows`: conditions at every sample ``k = 1..N-1``,
  ``lower <= coef . z_k <= upper``: the velocity floor of Eq. (10) and the
  user's state bounds (:class:`ctrlfric.StateBound`).  The banded form makes a
  one-state row a bound of its state variable and writes the others as rows;
  the condensed form generates them (only those a solution violates);
* :func:`slew_rows`: ``|w_{k+1} - w_k| <= slew / max|u|``
  (:class:`ctrlfric.SlewRate`);
* :func:`final_conditions`: the elastic final rows of Eqs. (5)-(7),
  ``|z_N - z_0 - alpha (z_f - z_0)| <= sigma + box``;
* the cut rows between samples (velocity, breakaway, sliding, state bounds),
  which ``ctrlfric._lp.sampled.RestToRestLP.cut_terms`` gives as
  ``state_coef . z_k + input_coef w_k + sigma >= bound``.

Each row's ``t_f`` derivative, which the reach LP's ``dphi/dt_f`` needs
(envelope theorem), comes from the model at ``t_f (1 + DERIVATIVE_STEP)``
(``ctrlfric._lp.responses.DERIVATIVE_STEP``): the bounds of these rows do
not move with ``t_f``, only the states they read (and, for the cut rows, the
Coulomb bias, which ``cut_terms`` gives at both times).

Adding a row kind that holds at the samples is one entry of
:func:`sample_rows`: both forms, the row generation of the condensed form and
the derivative take it from there.
"""

from dataclasses import dataclass

import numpy as np

from .responses import DERIVATIVE_STEP

__all__ = ["SampleRow", "SlewRows", "FinalConditions", "input_bounds", "sample_rows",
           "slew_rows", "final_conditions", "reach_derivative", "FLOOR"]

#: the key of the velocity floor among the sample rows (state bound ``b`` has key ``b``)
FLOOR = -1


@dataclass(frozen=True)
class SampleRow:
    """``lower <= coef . z_k <= upper`` at the samples ``k = 1..N-1`` (scaled).

    Attributes
    ----------
    key : int
        ``FLOOR`` (-1) for the velocity floor, ``b`` for state bound ``b``.
    coef : ndarray, shape (nstates,)
    lower, upper : float
        Either may be infinite.
    """

    key: int
    coef: np.ndarray
    lower: float
    upper: float

    @property
    def state(self):
        """The one state the row reads, or None where it reads several."""
        nonzero = np.flatnonzero(self.coef)
        return int(nonzero[0]) if nonzero.size == 1 else None

    def state_bounds(self):
        """``(lower, upper)`` on the one state the row reads (its variable bounds)."""
        c = self.coef[self.state]
        low, high = self.lower / c, self.upper / c
        return (low, high) if c > 0 else (high, low)


@dataclass(frozen=True)
class SlewRows:
    """``-1 <= scale (w_{k+1} - w_k) <= 1`` for ``k = 0..N-2``: ``scale = max|u| / slew``."""

    scale: float


@dataclass(frozen=True)
class FinalConditions:
    """The elastic final rows of the kept conditions ``used`` (positions in
    ``fixed_final``): ``|coef . z_N - z0 - alpha delta| <= sigma + box``.

    ``coef`` is ``mix`` times the unit rows of ``states``, and ``z0`` and
    ``delta`` are mixed alike: the conditions in the plant's modes where the
    LP has a ``ctrlfric._lp.sampled.RestToRestLP.final_mix``
    (``ctrlfric._lp.modal``), one per state (``mix`` None) otherwise.
    """

    used: np.ndarray
    states: np.ndarray
    coef: np.ndarray
    mix: np.ndarray | None
    z0: np.ndarray
    delta: np.ndarray
    box: np.ndarray


def input_bounds(lp, N):
    """Scaled bounds of the ``N`` inputs (Eqs. 13, 16), the first raised to break the body
    away (Eq. 11) where it starts at rest.

    Examples
    --------
    >>> import ctrlfric as cf
    >>> from ctrlfric._lp.sampled import RestToRestLP
    >>> plant = cf.plant.frictional_plant(cf.mass_spring_chain([1.0], []))
    >>> lp = RestToRestLP(plant, [0, 0], [1, 0], 0.0, 2.0, coulomb=0.5, static=0.6,
    ...                   time_scale=3.0, velocity_epsilon=1e-6, breakaway_margin=1e-6)
    >>> lower, upper = input_bounds(lp, 3)
    >>> lower.round(6).tolist(), upper.tolist()  # f_s / max|u| = 0.3 on the first
    ([0.300001, 0.0, 0.0], [1.0, 1.0, 1.0])
    """
    lower = np.full(N, lp.umin / lp.input_scale)
    upper = np.full(N, lp.umax / lp.input_scale)
    if lp.breakaway is not None:
        lower[0] = max(lower[0], lp.breakaway / lp.input_scale)
    return lower, upper


def sample_rows(lp):
    """The rows that hold at every sample, in key order (floor first).

    Examples
    --------
    >>> import ctrlfric as cf
    >>> from ctrlfric._lp.sampled import RestToRestLP
    >>> plant = cf.plant.frictional_plant(cf.mass_spring_chain([1.0, 1.0], 1.0))
    >>> lp = RestToRestLP(plant, [0] * 4, [1, 1, 0, 0], -1, 1, coulomb=0.1, static=0.2,
    ...                   time_scale=2.0, velocity_epsilon=1e-6, breakaway_margin=1e-6,
    ...                   state_bounds=[([-1, 1, 0, 0], -0.2, 0.2)])
    >>> [(row.key, row.state) for row in sample_rows(lp)]  # the floor on v1, a deflection
    [(-1, 2), (0, None)]
    """
    D = lp.state_scale
    rows = []
    if lp.frictional:
        v = lp.plant.velocity_index
        unit = np.zeros(D.size)
        unit[v] = 1.0
        rows.append(SampleRow(FLOOR, unit, lp.velocity_floor / D[v], np.inf))
    for b, (cb, lo, hi) in enumerate(lp.state_bounds):
        r = lp.bound_scale(b)
        rows.append(SampleRow(b, cb * D / r, lo / r, hi / r))
    return rows


def slew_rows(lp):
    """The slew-rate rows, or None without a :class:`~ctrlfric.SlewRate`."""
    if lp.slew_rate is None:
        return None
    return SlewRows(1.0 / (lp.slew_rate / lp.input_scale))


def final_conditions(lp, used, tf=None, N=None):
    """The final rows of the conditions ``used`` (positions in ``fixed_final``).

    With ``tf`` and ``N``, the conditions in the plant's modes that no input can
    move enough to matter are left free (an infinite box,
    ``ctrlfric._lp.sampled.RestToRestLP.negligible_final_rows``)."""
    used = np.asarray(used, dtype=int)
    D = lp.state_scale
    z0, zf = lp.x0 / D, lp.xf / D
    states = lp.fixed_final[used]
    mix = lp.final_mix if used.size == lp.fixed_final.size else None
    unit = np.eye(D.size)[states]
    start, delta = z0[states], (zf - z0)[states]
    box = lp.final_box[used]
    if mix is not None:
        unit, start, delta = mix @ unit, mix @ start, mix @ delta
        if tf is not None:
            box = np.where(lp.negligible_final_rows(tf, N), np.inf, box)
    return FinalConditions(used=used, states=states, coef=unit, mix=mix, z0=start,
                           delta=delta, box=box)


def reach_derivative(duals, row_change, tf):
    """``dphi/dt_f`` of a reach LP from its row duals (envelope theorem), either form.

    ``phi`` is the LP's optimal value; moving ``t_f`` moves the rows only, so
    at the solution ``dphi/dt_f = duals . d(row activities)/dt_f`` with the
    columns held fixed.  ``row_change(step)`` gives the change of every row's
    activity when ``t_f`` moves by ``step`` (the banded form differences its
    assembled rows, ``ctrlfric._lp.banded.BandedForm.row_change``; the
    condensed form writes each row's state from its knot at both times,
    ``ctrlfric._lp.condensed.CondensedLP.drift``); the step is
    ``DERIVATIVE_STEP t_f``.

    Examples
    --------
    >>> import numpy as np
    >>> # one row whose activity is t_f^2 with dual 3: dphi/dt_f = 3 * 2 t_f
    >>> round(reach_derivative(np.array([3.0]), lambda h: np.array([(2.0 + h)**2 - 4.0]), 2.0), 5)
    12.0
    """
    step = DERIVATIVE_STEP * tf
    return float(duals @ row_change(step)) / step
