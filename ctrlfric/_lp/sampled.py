"""The sampled rest-to-rest linear program of the paper (Eqs. 4-16).

For a fixed final time ``t_f`` and sample count ``N`` the input is held
constant on ``N`` intervals of length ``dt = t_f / N`` (zero-order hold,
Eq. 4).  With the frictional body's velocity kept positive the friction is the
constant bias ``f_c`` and the problem is linear:

* dynamics ``x_{k+1} = A_d x_k + B_d (u_k - f_c)`` (Eq. 4), discretised with
  :func:`control.sample_system`;
* final state ``x_{N+1} = x_f`` (Eqs. 5-7);
* frictional velocity ``>= eps`` at samples ``2..N`` (Eqs. 8-10);
* breakaway ``u_1 + (spring force) >= f_s + eps`` (Eq. 11; at rest with relaxed
  springs this is the paper's ``u_1 >= f_s + eps``);
* input bounds ``u_min <= u_k <= u_max`` (Eq. 13, or Eq. 16 with
  ``u_min = 0``).

The paper condenses the states away (Eqs. 7 and 12); ``ctrlfric._lp.condensed``
solves that form (in blocks, its sample rows generated) by HiGHS's dual
simplex, and :meth:`RestToRestLP.solve` with ``solver='auto'`` (the default)
tries it first.  This module's own form, the *banded* one, keeps the states as
variables: the constraint matrix is then banded and sparse, the velocity
constraints become simple bounds, and an interior-point solver's work grows
linearly with ``N``.  The two forms have the same feasible inputs.

With ``condense=True``, states that the frictional velocity does not depend
on (the sensitivity states of :func:`ctrlfric.augment_sensitivity`) are only
constrained at ``t_f`` and are not variables: their final value is condensed
into a few dense rows over the inputs
(``z_N = A_d^N z_0 + sum_k A_d^(N-1-k) (B_d u_k + b)``).  The banded part
then has the size of the physical plant, and a desensitized LP costs little
more than the regular one.  The scaled plant copies of :mod:`ctrlfric.model.robust`
stay variables: every copy repeats the rigid-body final rows, and such
nearly parallel dense rows stall interior-point solvers.

Scaling: positions are divided by the manoeuvre length ``L``, velocities by
``L / T`` (``T`` a time scale of the manoeuvre) and inputs by ``max|u|``, so
that every row is of order one and an absolute solver tolerance means the same
relative accuracy for a 1 mm and a 1 m move.

To search the minimum ``t_f`` the program is solved in *reach* form: maximise
the fraction ``alpha`` of the manoeuvre that can be completed, with an elastic
slack ``sigma`` on the final state so that every ``t_f`` gives an answer.  Its
value ``phi(t_f) = alpha - rho * sigma`` rises through 1 at the minimum time,
as long as ``rho`` exceeds what a unit of slack gains in ``alpha``: where a
reach solution passes the target while it still uses slack, ``rho`` is raised
(:meth:`RestToRestLP.stiffen_penalty`; a 50-mass chain's intersample cuts were
bought back with slack at ``rho = 1e3``, so the search never saw them).
The *exact* form is the paper's LP: the final state is reached.  It is
solved with ``alpha = 1`` as the smallest slack ``sigma``, which is 0
exactly when the target is reachable.  So close to the minimum time the
bare feasibility problem has a very thin feasible set, and the
interior-point method needs up to three times more iterations for it.

The reach LP also gives ``dphi/dt_f`` without another solve (envelope
theorem): with the solution ``x`` and the row marginals ``m`` fixed,
``dphi/dt_f = m . d(A x - b)/dt_f``, the derivative of the rows taken by a
forward difference of the assembled matrices.
"""

import copy
from dataclasses import dataclass, fields

import control as ct
import numpy as np
from scipy.linalg import expm

from ..model.intersample import IntersampleGrid, points_per_interval
from .backends.standard_form import SolverCache
from .banded import BandedForm
from .condensed import CondensedLP
from .cuts import CutSet
from .modal import NEGLIGIBLE_SHARE, modal_rows, negligible_modes
from .outcome import INFEASIBLE, SOLVED, SolveOutcome
from .policy import attempt
from .problem import SampledProblem
from .responses import condensed_final_response, implied_rows, propagate
from .rows import input_bounds

__all__ = ["RestToRestLP", "SampledSolution", "condensed_final_response", "implied_rows",
           "propagate"]

#: the quantities of the problem an LP reads through (``lp.x0`` is ``lp.problem.x0``)
_PROBLEM_NAMES = frozenset(f.name for f in fields(SampledProblem)) | {"frictional"}

#: the reach LP's penalty ``rho`` on the slack at the start of a design
ELASTIC_PENALTY = 1e3
#: ``rho`` grows by this factor each time a reach solution shows it too weak, up to
#: ``MAX_ELASTIC_PENALTY`` (beyond it the reach LP's cost spans more digits than its rows)
PENALTY_GROWTH = 10.0
MAX_ELASTIC_PENALTY = 1e6
#: ``rho`` is raised where a reach solution past the target pays at least this much of
#: ``phi`` for its slack (``rho sigma``: 14 on a 50-mass chain whose reach came from the
#: slack; 5e-3 on a desensitized 5-mass chain's coarse grid, where raising ``rho`` only
#: cost Clarabel its convergence)
SLACK_SHARE = 0.1
#: the exact LP counts as solved when its slack sigma <= tol (scaled rows): above the
#: interior-point method's accuracy floor on badly scaled chains (slacks of 1e-8 seen),
#: and its solution is checked independently to 1e-6 (ctrlfric.simulation.verify)
EXACT_TOLERANCE = 1e-7
#: steps within this relative distance of one discretised before are derived from it
NEAR_STEP = 1e-6


@dataclass
class SampledSolution:
    """A solution of the sampled LP at one final time.

    Attributes
    ----------
    tf, num_samples : float, int
    phi : float
        Reach value ``alpha - rho sigma`` (exact form: 1).
    inputs : ndarray, shape (N,)
        Input samples ``u_1..u_N`` in physical units.
    states : ndarray, shape (nstates, N + 1)
        LP-predicted states at the sample times.
    solver_status : str
    iterations : int
    dphi_dtf : float or None
        Derivative of ``phi`` in ``t_f`` (reach form, when asked for).
    backend : str
    bounds_checked : bool
        The state bounds were checked between the samples within the solve
        (:attr:`RestToRestLP.inline_bound_cuts`) and hold: no
        ``ctrlfric._lp.cuts.find_bound_cuts`` is needed.
    alpha, sigma : float
        The LP's fraction of the manoeuvre and its slack (scaled; the exact
        form: 1 and its slack), read by :meth:`RestToRestLP.stiffen_penalty`.
    """

    tf: float
    num_samples: int
    phi: float
    inputs: np.ndarray
    states: np.ndarray
    solver_status: str
    iterations: int
    dphi_dtf: float | None = None
    #: the backend that solved it: 'highs-condensed' (``ctrlfric._lp.condensed``),
    #: 'clarabel' or 'highs' (the banded LP)
    backend: str = ""
    bounds_checked: bool = False
    alpha: float = np.nan
    sigma: float = np.nan


class RestToRestLP:
    """Builder and solver of the sampled LP for one manoeuvre.

    The LP of a ``ctrlfric._lp.problem.SampledProblem`` (its read-only
    quantities read through the LP: ``lp.x0``, ``lp.state_scale`` ...) and what
    changes while a design is searched: the cut rows per sample count, the
    discretisations and Clarabel solvers kept, the condensed form with its warm
    bases.

    Parameters
    ----------
    plant : FrictionalPlant
    initial_state, final_state : ndarray
    umin, umax : float
    **settings
        The rest of the arguments of
        ``ctrlfric._lp.problem.SampledProblem.build`` (friction, time
        scale, ``eps`` of Eqs. 10-11, solver and tolerances, augmentation,
        state bounds, slew rate), documented there.
    """

    #: the reach LP's penalty ``rho`` on the slack (both forms; raised per LP by
    #: :meth:`stiffen_penalty`)
    elastic_penalty = ELASTIC_PENALTY

    def __init__(self, plant, initial_state, final_state, umin, umax, **settings):
        self._start(SampledProblem.build(plant, initial_state, final_state, umin, umax,
                                         **settings))

    @classmethod
    def of(cls, problem):
        """The LP of a ``ctrlfric._lp.problem.SampledProblem``."""
        lp = cls.__new__(cls)
        lp._start(problem)
        return lp

    def _start(self, problem):
        """The solver state around ``problem``: caches, cut rows, the condensed form."""
        object.__setattr__(self, "problem", problem)
        for name in _PROBLEM_NAMES:  # read through the LP as plain attributes (hot paths)
            object.__setattr__(self, name, getattr(problem, name))
        plant, nx = problem.plant, problem.plant.nstates
        self._continuous = ct.ss(plant.A, plant.B[:, None], np.eye(nx), np.zeros((nx, 1)))
        self._banded = None
        #: Clarabel solvers kept between LPs of one sparsity pattern (the banded backends')
        self.solver_cache = SolverCache()
        self._condensed = None
        self._states = {}
        self._steps = {}
        self._cut_terms = {}
        self._final_mix = False  # not computed yet (None: the conditions stay per state)
        self._negligible = {}  # (tf, N): final conditions left free
        self.intersample = IntersampleGrid(plant.A, plant.B, plant.velocity_index)
        self.bound_grids = [IntersampleGrid(plant.A, plant.B, row=c)
                            for c, _, _ in problem.state_bounds]
        self.cuts = {}
        #: ``(N, band)``: on grid ``N`` the condensed LP adds the state-bound points
        #: between samples that a relaxation passes as rows of the same solve (exact
        #: LPs, and reach LPs with a value within ``band`` of 1); None: never
        self.inline_bound_cuts = None

    @property
    def final_mix(self):
        """The mix of the final conditions in the plant's modes
        (``ctrlfric._lp.modal.modal_rows``), or None where they stay one per scaled
        state: a condition left free, a tolerance box, or a condition that may be
        dropped as implied (the banded form's condensed states) keep them per state."""
        if self._final_mix is False:
            mix = None
            nx = self.plant.nstates
            if (self.fixed_final.size == nx and not self.final_box.any()
                    and not self.implied_candidates.any()):
                D = self.state_scale
                mix = modal_rows(self.plant.A * D[None, :] / D[:, None],
                                 self.plant.B * self.input_scale / D, self.time_scale)
            self._final_mix = mix
        return self._final_mix

    def __setattr__(self, name, value):
        if name in _PROBLEM_NAMES or name == "problem":
            raise AttributeError(f"{name!r} belongs to the LP's SampledProblem, which does "
                                 "not change; build another problem instead")
        object.__setattr__(self, name, value)

    def solver_state(self, name, make):
        """The state backend ``name`` keeps between this LP's solves (``make()`` on first
        use): warm bases, rows in play."""
        if name not in self._states:
            self._states[name] = make()
        return self._states[name]

    @property
    def inline_cut_rounds(self):
        """Rounds of state-bound cuts the backends added within their solves."""
        return sum(getattr(state, "inline_rounds", 0) for state in self._states.values())

    @classmethod
    def for_manoeuvre(cls, manoeuvre, augmentation=None, **settings):
        """The LP of a :class:`~ctrlfric.model.manoeuvre.Manoeuvre`, mirrored to the positive
        direction, on an :class:`~ctrlfric.model.augmentation.Augmentation`
        (``ctrlfric._lp.problem.SampledProblem.for_manoeuvre``).

        Examples
        --------
        >>> import ctrlfric as cf
        >>> sys = cf.mass_spring_chain([1, 1], 1.0)
        >>> m = cf.Manoeuvre(sys, [-1, -1, 0, 0], umax=1)
        >>> lp = RestToRestLP.for_manoeuvre(m, velocity_epsilon=1e-6, breakaway_margin=1e-6)
        >>> lp.xf, (lp.umin, lp.umax)
        (array([1., 1., 0., 0.]), (-1.0, 1.0))
        """
        return cls.of(SampledProblem.for_manoeuvre(manoeuvre, augmentation, **settings))

    # ------------------------------------------------------------------
    def cut_set(self, N, dt):
        """The ``ctrlfric._lp.cuts.CutSet`` of ``N`` (made on first use at ``dt``)."""
        if N not in self.cuts:
            points = points_per_interval(dt, self.intersample.period)
            self.cuts[N] = CutSet(points)
        return self.cuts[N]

    def add_cuts(self, N, dt, velocity=(), breakaway=(), bounds=()):
        """Add cut rows at ``N`` samples (see ``ctrlfric._lp.cuts.find_cuts``).

        After :meth:`keep_sliding`, the ``breakaway`` samples become sliding rows.
        """
        cuts = self.cut_set(N, dt)
        cuts.velocity.update(velocity)
        (cuts.sliding if cuts.sliding_speed > 0 else cuts.breakaway).update(breakaway)
        cuts.bounds.update(bounds)

    def keep_sliding(self, N, speed):
        """Cut restarts from stiction at ``N`` samples by keeping the body sliding.

        A breakaway row (``force_k >= f_s``) is the right cut only while the
        body stops just before sample ``k``: it stays in the LP at every other
        ``t_f`` too, where it forces a push at ``k`` that the motion does not
        need.  Where a stick-slip motion restarts at many samples in turn
        (a heavy body behind the frictional one, a short move), such rows
        accumulate until no ``t_f`` is feasible (58 on a four-mass chain whose
        LP without them is feasible at every ``t_f`` tried).  Here every
        breakaway row becomes the row ``v_k >= eps + speed`` (the body does not
        stop at ``k``, so it need not break loose there), and so does every
        later breakaway cut.  That too removes inputs, but accumulates towards
        a motion that never sticks, which exists wherever the LP of Eq. (10)
        has room above its floor.

        Parameters
        ----------
        N : int
            Sample count whose cuts change.
        speed : float
            Speed above the floor ``eps`` that the body keeps at those samples
            (physical units; the design uses two stuck tolerances).

        Returns
        -------
        int
            The breakaway rows turned into sliding rows.

        Examples
        --------
        >>> import ctrlfric as cf
        >>> plant = cf.plant.frictional_plant(cf.mass_spring_chain([1.0], []))
        >>> lp = RestToRestLP(plant, [0, 0], [1, 0], 0.0, 2.0, coulomb=0.5, static=0.6,
        ...                   time_scale=3.0, velocity_epsilon=1e-6, breakaway_margin=1e-6)
        >>> lp.add_cuts(30, 0.1, breakaway=[10])
        >>> lp.keep_sliding(30, 0.5), lp.cuts[30].breakaway, lp.cuts[30].sliding
        (1, set(), {10})
        >>> sol = lp.solve(3.0, 30, exact=True)  # the body keeps 0.5 at t_10 = 1 s
        >>> bool(sol.states[1, 10] >= 0.5)
        True
        """
        cuts = self.cuts.get(N)
        if cuts is None:
            return 0
        moved = len(cuts.breakaway)
        cuts.sliding.update(cuts.breakaway)
        cuts.breakaway.clear()
        cuts.sliding_speed = float(speed)
        self._cut_terms.clear()
        return moved

    def take_restart_rows(self, N):
        """Remove the breakaway and sliding rows at ``N`` samples; return the cut rows
        as they were.

        Both remove inputs that never stop: a breakaway row forces a push at a
        sample where some provisional solution stopped, a sliding row keeps the
        body above the floor there.  Without them the LP is a relaxation of the
        design's problem (the first breakaway, Eq. 11, and the velocity rows stay),
        so an infeasible answer bounds the minimum time from below
        (``ctrlfric._lp.rounds.CutSearch.run``).

        Returns
        -------
        CutSet or None
            A copy of the cut rows before, for :meth:`restore_cuts` (None: none).

        Examples
        --------
        >>> import ctrlfric as cf
        >>> plant = cf.plant.frictional_plant(cf.mass_spring_chain([1.0], []))
        >>> lp = RestToRestLP(plant, [0, 0], [1, 0], 0.0, 2.0, coulomb=0.5, static=0.6,
        ...                   time_scale=3.0, velocity_epsilon=1e-6, breakaway_margin=1e-6)
        >>> lp.add_cuts(30, 0.1, breakaway=[10])
        >>> saved = lp.take_restart_rows(30)
        >>> lp.cuts[30].breakaway, saved.breakaway
        (set(), {10})
        >>> lp.restore_cuts(30, saved); lp.cuts[30].breakaway
        {10}
        """
        cuts = self.cuts.get(N)
        if cuts is None:
            return None
        saved = copy.deepcopy(cuts)
        cuts.breakaway.clear()
        cuts.sliding.clear()
        cuts.sliding_speed = 0.0
        self._cut_terms.clear()
        return saved

    def restore_cuts(self, N, saved):
        """The cut rows at ``N`` set back to ``saved`` (:meth:`take_restart_rows`)."""
        if saved is None:
            self.cuts.pop(N, None)
        else:
            self.cuts[N] = saved
        self._cut_terms.clear()

    def bound_scale(self, b):
        """``r = max |c_i D_i|`` of state bound ``b``: its rows are divided by it."""
        return self.problem.bound_scales[b]

    def cut_terms(self, tf, N, keys=False):
        """The cut rows at ``N`` as ``state_coef . z_k + input_coef w_k + sigma >= bound``.

        Intersample velocity, breakaway and state bounds between samples (scaled
        coordinates ``z = x / D``, ``w = u / max|u|``); elastic like the final rows: a
        cut may be missed by the slack ``sigma``, so the reach LP always has an answer
        and the exact LP (``sigma = 0``) enforces every cut.

        Returns
        -------
        k : ndarray of int, shape (m,)
            Sample of each row (0: the initial state, a constant).
        state_coef : ndarray, shape (m, nstates)
        input_coef, bound : ndarray, shape (m,)
        keys : list of tuple
            With ``keys=True``: what each row is, ``('velocity', k, fraction)``,
            ``('breakaway', k)``, ``('sliding', k)`` or ``('bound', b, k, fraction, side)``.
        """
        cuts = self.cuts.get(N) or CutSet(0)
        # kept for the last few final times: each LP reads them up to three times
        key = (float(tf), int(N), len(cuts.velocity), len(cuts.breakaway), len(cuts.bounds),
               len(cuts.sliding))
        hit = self._cut_terms.get(key)
        if hit is None:
            hit = self._cut_terms_at(tf, N)
            if len(self._cut_terms) >= 8:
                self._cut_terms.pop(next(iter(self._cut_terms)))
            self._cut_terms[key] = hit
        return hit if keys else hit[:4]

    def _cut_terms_at(self, tf, N):
        """:meth:`cut_terms` computed, with the keys."""
        cuts = self.cuts.get(N) or CutSet(0)
        plant, D, s = self.plant, self.state_scale, self.input_scale
        vel = plant.velocity_index
        terms, names = [], []
        Dv, floor = D[vel], self.velocity_floor
        velocity = sorted(cuts.velocity)  # v >= eps
        if velocity:
            C, G = self.intersample.rows_at(tf / N, [f for _, f in velocity])
            for (k, fraction), c, g in zip(velocity, C, G, strict=True):
                terms.append((k, c * D / Dv, g * s / Dv, (g * self.coulomb + floor) / Dv))
                names.append(("velocity", k, fraction))
        for k in sorted(cuts.breakaway):
            terms.append((k, plant.A[vel] * D / (plant.input_gain * s), 1.0,
                          self.breakaway_force / s))
            names.append(("breakaway", k))
        unit = np.zeros(plant.nstates)
        unit[vel] = 1.0
        for k in sorted(cuts.sliding):  # v_k >= eps + speed
            terms.append((k, unit, 0.0, (floor + cuts.sliding_speed) / Dv))
            names.append(("sliding", k))
        self._bound_terms(tf, N, sorted(cuts.bounds), terms, names)
        return self._stack_terms(terms) + (names,)

    def bound_cut_terms(self, tf, N, bounds):
        """:meth:`cut_terms` of the state-bound cuts ``bounds`` alone, ``(b, k, f)`` in
        that order, with their keys (the condensed LP adds them during a solve).

        Examples
        --------
        >>> import ctrlfric as cf
        >>> plant = cf.plant.frictional_plant(cf.mass_spring_chain([1.0, 1.0], 1.0))
        >>> lp = RestToRestLP(plant, [0, 0, 0, 0], [1, 1, 0, 0], -1, 1, time_scale=2.0,
        ...                   velocity_epsilon=1e-6, breakaway_margin=1e-6,
        ...                   state_bounds=[([-1, 1, 0, 0], -0.2, 0.2)])
        >>> k, state_coef, input_coef, bound, keys = lp.bound_cut_terms(6.0, 6, [(0, 2, 0.5)])
        >>> k.tolist(), keys  # a row for each side of |x2 - x1| <= 0.2 at t_2 + dt / 2
        ([2, 2], [('bound', 0, 2, 0.5, -1), ('bound', 0, 2, 0.5, 1)])
        """
        terms, names = [], []
        self._bound_terms(tf, N, bounds, terms, names)
        return self._stack_terms(terms) + (names,)

    def _bound_terms(self, tf, N, bounds, terms, names):
        """Append the rows of the bound cuts ``bounds`` to ``terms`` and their keys to
        ``names``: ``lower <= c . x(t_k + f dt) <= upper``, one row per finite side."""
        D, s, fc = self.state_scale, self.input_scale, self.coulomb or 0.0
        rows = {}  # each bound's rows at its cut points, one batch of exponentials
        for b in {cut[0] for cut in bounds}:
            fractions = [f for bb, _, f in bounds if bb == b]
            rows[b] = iter(zip(*self.bound_grids[b].rows_at(tf / N, fractions), strict=True))
        for b, k, fraction in bounds:
            _, lo, hi = self.state_bounds[b]
            r = self.bound_scale(b)
            c, g = next(rows[b])
            if np.isfinite(lo):
                terms.append((k, c * D / r, g * s / r, (lo + g * fc) / r))
                names.append(("bound", b, k, fraction, -1))
            if np.isfinite(hi):
                terms.append((k, -c * D / r, -g * s / r, -(hi + g * fc) / r))
                names.append(("bound", b, k, fraction, 1))

    def _stack_terms(self, terms):
        """``(k, state_coef, input_coef, bound)`` arrays of a list of row terms."""
        n = self.plant.nstates
        if not terms:
            return np.zeros(0, int), np.zeros((0, n)), np.zeros(0), np.zeros(0)
        k, state_coef, input_coef, bound = zip(*terms, strict=True)
        return (np.asarray(k, int), np.asarray(state_coef, float).reshape(-1, n),
                np.asarray(input_coef, float), np.asarray(bound, float))

    def discretize(self, dt):
        """ZOH matrices ``(A_d, B_d)`` for step ``dt`` (Eq. 4), via python-control.

        The last few steps are kept (a search solves several LPs, and their
        derivatives, at one ``t_f``).  Within ``1e-6 dt`` of a step discretised
        before (the derivative's second LP, the bracket's ends) the semigroup
        property gives them from that one:
        ``[A_d(dt + d), B_d(dt + d)] = A_d(dt) [e^{A d}, int_0^d e^{A s} B ds]
        + [0, B_d(dt)]``, exact up to rounding, with one small exponential.
        """
        for dt0, (Ad0, Bd0) in self._steps.items():
            delta = dt - dt0
            if delta == 0.0:
                return Ad0, Bd0
            if abs(delta) <= NEAR_STEP * dt0:
                n = Ad0.shape[0]
                aug = np.zeros((n + 1, n + 1))
                aug[:n, :n], aug[:n, n] = self.plant.A, self.plant.B
                E = expm(aug * delta)
                return Ad0 @ E[:n, :n], Ad0 @ E[:n, n] + Bd0
        sysd = ct.sample_system(self._continuous, dt, method="zoh")
        Ad, Bd = np.asarray(sysd.A), np.asarray(sysd.B).ravel()
        if len(self._steps) >= 8:
            self._steps.pop(next(iter(self._steps)))
        self._steps[float(dt)] = (Ad, Bd)
        return Ad, Bd

    def scaled_model(self, tf, N):
        """Scaled ZOH model ``z_{k+1} = As z_k + Bs u_k + bias`` of every state."""
        Ad, Bd = self.discretize(tf / N)
        D = self.state_scale
        As = (Ad * D[None, :]) / D[:, None]
        Bs = Bd * self.input_scale / D
        bias = -Bd * (self.coulomb or 0.0) / D
        return As, Bs, bias

    def negligible_final_rows(self, tf, N):
        """The final conditions in the plant's modes left free at ``tf`` on ``N`` samples
        (``ctrlfric._lp.modal.negligible_modes``: no input within the bounds moves
        them enough to matter); all False without a mix."""
        mix = self.final_mix
        if mix is None:
            return np.zeros(self.fixed_final.size, bool)
        key = (float(tf), int(N))
        hit = self._negligible.get(key)
        if hit is None:
            D = self.state_scale
            z0, zf = self.x0 / D, self.xf / D
            G, h = condensed_final_response(*self.scaled_model(tf, N), z0, N,
                                            np.arange(z0.size))
            lower, upper = input_bounds(self, N)
            hit = negligible_modes(mix, G, h, mix @ z0, mix @ (zf - z0),
                                   np.maximum(np.abs(lower), np.abs(upper)),
                                   NEGLIGIBLE_SHARE * min(1.0, self.time_scale / tf))
            if len(self._negligible) >= 8:
                self._negligible.pop(next(iter(self._negligible)))
            self._negligible[key] = hit
        return hit

    def kept_final_rows(self, G, h):
        """Positions in ``fixed_final`` of the final conditions kept, both LP forms.

        ``z_N[fixed] = G w + h`` (scaled); a condition on a state outside
        ``tracked`` with no tolerance box is dropped when the others imply it
        (:func:`implied_rows`, candidates :attr:`implied_candidates`).
        """
        fixed = self.fixed_final
        z0, zf = self.x0 / self.state_scale, self.xf / self.state_scale
        offsets = np.column_stack([h - z0[fixed], (zf - z0)[fixed]])
        return np.flatnonzero(~implied_rows(G, offsets, candidates=self.implied_candidates))

    def build(self, tf, N, exact=False, final_rows=None):
        """The banded LP at ``tf`` (``ctrlfric._lp.banded.BandedForm.build``)."""
        return self.banded_form.build(tf, N, exact=exact, final_rows=final_rows)

    @property
    def banded_form(self):
        """The ``ctrlfric._lp.banded.BandedForm`` of this LP (made on first use)."""
        if self._banded is None:
            self._banded = BandedForm(self)
        return self._banded

    def solve(self, tf, N, exact=False, derivative=False, solver=None, time_limit=None):
        """Solve the LP at ``tf``; return a :class:`SampledSolution`.

        ``derivative=True`` (reach form) also fills ``dphi_dtf``; ``solver``
        overrides the LP's backend for this solve; ``time_limit`` (s) stops
        HiGHS (a :class:`SolverError`).  The answer of
        ``ctrlfric._lp.policy.attempt``, as a solution or an exception;
        the design's search reads the outcome itself.

        Raises
        ------
        InfeasibleError
            The exact LP has no solution at ``tf``, or the reach LP cannot keep
            the velocity positive at all.
        SolverError
            The solver failed (numerical trouble).
        """
        return attempt(self, tf, N, exact=exact, derivative=derivative, solver=solver,
                       time_limit=time_limit).result()

    @property
    def condensed_form(self):
        """The ``ctrlfric._lp.condensed.CondensedLP`` of this LP (made on first use;
        it keeps the dual simplex's rows in play and bases per grid)."""
        if self._condensed is None:
            self._condensed = CondensedLP(self)
        return self._condensed

    def infeasible_message(self, tf, N, exact, message):
        """What an infeasible LP at ``tf`` means, with the solver's ``message``."""
        what = "reach the final state" if exact else "keep the frictional velocity positive"
        if self.state_bounds or self.slew_rate is not None:
            what += " within the state bounds and slew rate"
        return (f"the sampled LP cannot {what} at t_f = {tf:.6g} s with N = {N} "
                f"({message})")

    def sampled_outcome(self, tf, N, exact, u, z, alpha, sigma, status, iterations,
                        backend=""):
        """The outcome of scaled inputs ``u`` and states ``z`` (either LP form): solved, or,
        for an exact LP whose slack ``sigma`` exceeds ``EXACT_TOLERANCE``, infeasible with
        that slack (the target is missed: evidence)."""
        if exact and sigma > EXACT_TOLERANCE:
            return SolveOutcome(INFEASIBLE, float(tf), slack=float(sigma), backend=backend,
                                message=(f"the sampled LP cannot reach the final state at "
                                         f"t_f = {tf:.6g} s with N = {N} (it misses it by "
                                         f"{sigma:.2g} in scaled units)"))
        states = z * self.state_scale[:, None]
        states[:, 0] = self.x0
        inputs = u * self.input_scale
        phi = 1.0 if exact else float(alpha - self.elastic_penalty * sigma)
        solution = SampledSolution(tf=float(tf), num_samples=N, phi=phi, inputs=inputs,
                                   states=states, solver_status=status, iterations=iterations,
                                   backend=backend, alpha=float(alpha), sigma=float(sigma))
        return SolveOutcome(SOLVED, float(tf), solution=solution, backend=backend)

    def stiffen_penalty(self, solution):
        """Raise ``rho`` where the reach ``solution`` bought reach with slack.

        ``phi = alpha - rho sigma`` crosses 1 at the minimum time only while a
        unit of slack gains less than ``rho`` in ``alpha``.  A reach solution
        past the target (``alpha > 1``) that pays ``rho sigma >= SLACK_SHARE``
        for its slack shows that it gains more: it misses rows that the exact
        LP must meet (intersample cuts at 2e-4 m/s below the floor on a 50-mass
        chain, ``alpha = 14.5``, ``sigma = 0.014``), and its ``phi`` says
        nothing of the minimum time.  ``rho`` then grows by ``PENALTY_GROWTH``,
        up to ``MAX_ELASTIC_PENALTY``.

        Returns
        -------
        bool
            True where ``rho`` was raised: the reach LP is to be solved again,
            and points found above the root with the weaker penalty are stale
            (a larger ``rho`` only lowers ``phi``: those below stay below).

        Examples
        --------
        >>> import ctrlfric as cf
        >>> plant = cf.plant.frictional_plant(cf.mass_spring_chain([1.0], []))
        >>> lp = RestToRestLP(plant, [0, 0], [1, 0], -1.0, 1.0, time_scale=2.0,
        ...                   velocity_epsilon=1e-6, breakaway_margin=1e-6)
        >>> sol = lp.solve(3.0, 40)                 # a unit mass past its minimum time
        >>> lp.stiffen_penalty(sol), lp.elastic_penalty   # no slack used: rho stays
        (False, 1000.0)
        """
        if not (solution.alpha > 1.0 and self.elastic_penalty * solution.sigma >= SLACK_SHARE) \
                or self.elastic_penalty >= MAX_ELASTIC_PENALTY:
            return False
        self.elastic_penalty = min(self.elastic_penalty * PENALTY_GROWTH, MAX_ELASTIC_PENALTY)
        return True

    def final_error(self, solution):
        """Largest scaled error of the fixed final states when the solution's inputs are
        propagated through the LP's discrete model (not its state variables)."""
        tf, N = solution.tf, solution.num_samples
        As, Bs, bias = self.scaled_model(tf, N)
        z = propagate(As, Bs, bias, self.x0 / self.state_scale, solution.inputs /
                      self.input_scale)
        fixed = self.fixed_final
        return float(np.max(np.abs(z[fixed, -1] - (self.xf / self.state_scale)[fixed])))
