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

The paper condenses the states away (Eqs. 7 and 12); :mod:`ctrlfric._lp.condensed`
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
value ``phi(t_f) = alpha - rho * sigma`` rises through 1 at the minimum time.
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

from dataclasses import dataclass

import control as ct
import numpy as np
import scipy.sparse as sp
from scipy.linalg import expm

from ..exceptions import InfeasibleError
from ..model.augmentation import NoAugmentation
from ..model.intersample import IntersampleGrid, points_per_interval
from ..model.manoeuvre import input_span
from .backends.standard_form import LinearProgram, SolverCache
from .condensed import CondensedLP
from .cuts import CutSet
from .outcome import INFEASIBLE, SOLVED, SolveOutcome
from .policy import attempt
from .responses import DERIVATIVE_STEP, condensed_final_response, implied_rows, propagate
from .rows import final_conditions, input_bounds, sample_rows, slew_rows

__all__ = ["RestToRestLP", "SampledSolution", "condensed_final_response", "implied_rows",
           "propagate"]

ELASTIC_PENALTY = 1e3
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
        :func:`~ctrlfric._lp.cuts.find_bound_cuts` is needed.
    """

    tf: float
    num_samples: int
    phi: float
    inputs: np.ndarray
    states: np.ndarray
    solver_status: str
    iterations: int
    dphi_dtf: float | None = None
    #: the backend that solved it: 'highs-condensed' (:mod:`ctrlfric._lp.condensed`),
    #: 'clarabel' or 'highs' (the banded LP)
    backend: str = ""
    bounds_checked: bool = False


class RestToRestLP:
    """Builder and solver of the sampled LP for one manoeuvre.

    Parameters
    ----------
    plant : FrictionalPlant
        Continuous plant (see :func:`ctrlfric.model.plant.frictional_plant`).
    initial_state, final_state : ndarray
        Boundary states (Eq. 5); the frictional body moves in the positive
        direction (the caller mirrors negative moves).
    umin, umax : float
        Input bounds (Eq. 13 or 16).
    coulomb, static : float
        Friction forces; ``None`` for the frictionless problem, which then has
        no velocity or breakaway constraint.
    time_scale : float
        Reference time ``T`` of the manoeuvre used for scaling.
    velocity_epsilon : float
        ``eps`` of Eq. (10) relative to ``L / T``.
    breakaway_margin : float
        ``eps`` of Eq. (11) relative to ``max(|umin|, |umax|)``.
    solver, tol : str, float
        LP backend and its absolute tolerance: ``'auto'`` (the condensed form
        of :mod:`ctrlfric._lp.condensed` first, the banded one by Clarabel where it
        defers), or a banded backend of :mod:`ctrlfric._lp.backends`
        (``'clarabel'``, the default here, or ``'highs'``).
    exact_tol : float, optional
        Tolerance of the exact LP (default ``tol``).  The dynamics rows'
        residuals add up over the ``N`` steps in the final state of the
        propagated input, so the design LP is solved more tightly.
    free_final : sequence of int, optional
        States whose final value is left free (see
        :attr:`ctrlfric.model.sensitivity.SensitivityModel.free_final`).
    final_tolerance : ndarray, optional
        Per-state half-width of the final box, in scaled units (0: exact,
        the default); used by the range-robust design.
    state_scale : callable, optional
        ``state_scale(L, L / T)`` returns the scale of every state; default:
        ``L`` for positions and ``L / T`` for velocities of a mechanical
        plant, ``L`` for every state otherwise.
    condense : bool, optional
        Condense the states that the frictional velocity does not depend on
        into final rows (see the module notes).  For models whose final
        conditions are independent, such as sensitivity models.
    state_bounds : sequence of (ndarray, float, float), optional
        ``(c, lower, upper)``: ``lower <= c . x <= upper`` at samples ``1..N-1``
        (in this LP's coordinates, ``c`` over all of its states) and, through
        cuts, between the samples (:class:`ctrlfric.StateBound`).
    slew_rate : float, optional
        Largest ``|u_{k+1} - u_k|`` (:class:`ctrlfric.SlewRate`).
    """

    #: the reach LP's penalty ``rho`` on the slack (both forms)
    elastic_penalty = ELASTIC_PENALTY

    def __init__(self, plant, initial_state, final_state, umin, umax, *, coulomb=None,
                 static=None, time_scale, velocity_epsilon, breakaway_margin,
                 solver="clarabel", tol=1e-9, state_scale=None, free_final=(),
                 final_tolerance=None, condense=False, exact_tol=None, state_bounds=(),
                 slew_rate=None):
        self.plant = plant
        self.x0 = np.asarray(initial_state, float)
        self.xf = np.asarray(final_state, float)
        self.umin, self.umax = float(umin), float(umax)
        self.coulomb = coulomb
        self.static = static
        self.solver, self.tol = solver, tol
        self.exact_tol = tol if exact_tol is None else exact_tol
        nx = plant.nstates
        self.input_scale = input_span(self.umin, self.umax)
        length = plant.move_length(self.x0, self.xf)
        if state_scale is None:
            scale = plant.state_scale(length, length / time_scale)
        else:
            scale = np.asarray(state_scale(length, length / time_scale), dtype=float)
        self.state_scale = scale
        self.fixed_final = np.setdiff1d(np.arange(nx), np.asarray(free_final, dtype=int))
        tol_box = np.zeros(nx) if final_tolerance is None else np.asarray(final_tolerance, float)
        self.final_box = tol_box[self.fixed_final]
        self.length = length
        self.time_scale = time_scale
        self.velocity_floor = velocity_epsilon * length / time_scale
        self.frictional = coulomb is not None
        #: force that breaks the body away: f_s plus the margin of Eq. (11)
        self.breakaway_force = (static + breakaway_margin * self.input_scale
                                if self.frictional else None)
        self.breakaway = None
        v0 = self.x0[plant.velocity_index]
        if self.frictional and v0 == 0.0:
            spring0 = plant.applied_force(self.x0, 0.0)
            self.breakaway = self.breakaway_force - spring0
            if self.breakaway > self.umax:
                raise InfeasibleError(
                    f"the first input must exceed {self.breakaway:g} to break the "
                    f"frictional body away (Eq. 11), above umax = {self.umax:g}; raise umax")
        self.state_bounds = [(np.asarray(c, float), float(lo), float(hi))
                             for c, lo, hi in state_bounds]
        self.slew_rate = None if slew_rate is None else float(slew_rate)
        self._bound_scales = [float(np.max(np.abs(c * self.state_scale)))
                              for c, _, _ in self.state_bounds]
        if condense:
            bounded = [int(i) for c, _, _ in self.state_bounds for i in np.flatnonzero(c)]
            self.tracked, self.condensed = tracked_states(plant.A, plant.velocity_index,
                                                          also=bounded)
        else:
            self.tracked, self.condensed = np.arange(nx), np.arange(0)
        self._continuous = ct.ss(plant.A, plant.B[:, None], np.eye(nx), np.zeros((nx, 1)))
        self._pattern = {}
        #: Clarabel solvers kept between LPs of one sparsity pattern (the banded backends')
        self.solver_cache = SolverCache()
        self._condensed = None
        self._steps = {}
        self._cut_terms = {}
        self.intersample = IntersampleGrid(plant.A, plant.B, plant.velocity_index)
        self.bound_grids = [IntersampleGrid(plant.A, plant.B, row=c)
                            for c, _, _ in self.state_bounds]
        self.cuts = {}
        #: ``(N, band)``: on grid ``N`` the condensed LP adds the state-bound points
        #: between samples that a relaxation passes as rows of the same solve (exact
        #: LPs, and reach LPs with a value within ``band`` of 1); None: never
        self.inline_bound_cuts = None
        #: rounds of such cuts added so far
        self.inline_cut_rounds = 0
        #: final conditions that may be dropped as implied: condensed states, no box
        self.implied_candidates = (~np.isin(self.fixed_final, self.tracked)
                                   & (self.final_box == 0))

    @classmethod
    def for_manoeuvre(cls, manoeuvre, augmentation=None, **settings):
        """The LP of a :class:`~ctrlfric.model.manoeuvre.Manoeuvre`, mirrored to the positive
        direction, on an :class:`~ctrlfric.model.augmentation.Augmentation`.

        Parameters
        ----------
        manoeuvre : Manoeuvre
        augmentation : Augmentation, optional
            Default: none (the physical plant).
        **settings
            ``velocity_epsilon``, ``breakaway_margin``, ``solver``, ``tol``,
            ``exact_tol`` as in the constructor.

        Examples
        --------
        >>> import ctrlfric as cf
        >>> sys = cf.mass_spring_chain([1, 1], 1.0)
        >>> m = cf.Manoeuvre(sys, [-1, -1, 0, 0], umax=1)
        >>> lp = RestToRestLP.for_manoeuvre(m, velocity_epsilon=1e-6, breakaway_margin=1e-6)
        >>> lp.xf, (lp.umin, lp.umax)
        (array([1., 1., 0., 0.]), (-1.0, 1.0))
        """
        aug = NoAugmentation(manoeuvre.plant) if augmentation is None else augmentation
        frictional = manoeuvre.friction is not None
        return cls(aug.plant, aug.extend(manoeuvre.mirror(manoeuvre.initial_state)),
                   aug.extend(manoeuvre.mirror(manoeuvre.final_state)), manoeuvre.lower,
                   manoeuvre.upper, coulomb=manoeuvre.coulomb if frictional else None,
                   static=manoeuvre.static if frictional else None,
                   time_scale=manoeuvre.time_scale, state_scale=aug.state_scale,
                   free_final=aug.free_final, final_tolerance=aug.final_tolerance(),
                   condense=aug.condense, **settings)

    # ------------------------------------------------------------------
    def cut_set(self, N, dt):
        """The :class:`~ctrlfric._lp.cuts.CutSet` of ``N`` (made on first use at ``dt``)."""
        if N not in self.cuts:
            points = points_per_interval(dt, self.intersample.period)
            self.cuts[N] = CutSet(points)
        return self.cuts[N]

    def add_cuts(self, N, dt, velocity=(), breakaway=(), bounds=()):
        """Add cut rows at ``N`` samples (see :func:`ctrlfric._lp.cuts.find_cuts`).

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

    def bound_scale(self, b):
        """``r = max |c_i D_i|`` of state bound ``b``: its rows are divided by it."""
        return self._bound_scales[b]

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

    def _cut_rows(self, tf, N, nvar):
        """Elastic inequality rows ``A x <= b`` beyond the paper's (scaled), or None.

        The cuts at ``N`` (:meth:`cut_terms`), the state bounds at the samples
        and the slew-rate rows, on the banded LP's variables.
        """
        if not (self.cuts.get(N) or self.state_bounds or self.slew_rate is not None):
            return None
        V, D = self.tracked, self.state_scale
        nv, nz = V.size, V.size * N
        k, state_coef, input_coef, bound = self.cut_terms(tf, N)
        m = k.size
        # state_coef . z_k + input_coef w_k + sigma >= bound, written as -(...) <= -bound
        inner = np.flatnonzero(k > 0)
        rows = np.r_[np.repeat(inner, nv), np.arange(m), np.arange(m)]
        cols = np.r_[((k[inner] - 1)[:, None] * nv + np.arange(nv)).ravel(), nz + k,
                     np.full(m, nz + N + 1)]
        vals = np.r_[-state_coef[inner][:, V].ravel(), -input_coef, -np.ones(m)]
        const = np.where(k == 0, state_coef @ (self.x0 / D), 0.0)
        A = sp.csr_matrix((vals, (rows, cols)), shape=(m, nvar))
        blocks, rhs = [A], [const - bound]
        for block, bound in self._path_rows(N, nvar):
            blocks.append(block)
            rhs.append(bound)
        return sp.vstack(blocks, format="csr"), np.concatenate(rhs)

    def _path_rows(self, N, nvar):
        """Rows of the state bounds at samples ``1..N-1`` and of the slew rate (scaled,
        hard: a sampled trajectory at rest or in steady motion meets them, and a slack
        column shared by thousands of rows would slow the factorisation)."""
        V = self.tracked
        nv, nz = V.size, V.size * N
        k = np.arange(1, N)
        for row in sample_rows(self):
            if row.state is not None:
                continue  # variable bounds (build)
            rows = np.repeat(np.arange(N - 1), nv)
            cols = ((k - 1)[:, None] * nv + np.arange(nv)[None, :]).ravel()
            G = sp.csr_matrix((np.tile(row.coef[V], N - 1), (rows, cols)), shape=(N - 1, nvar))
            if np.isfinite(row.upper):
                yield G, np.full(N - 1, row.upper)
            if np.isfinite(row.lower):
                yield -G, np.full(N - 1, -row.lower)
        slew = slew_rows(self)
        if slew is not None:  # |w_{k+1} - w_k| <= slew / s
            j = np.arange(N - 1)
            G = sp.csr_matrix((np.r_[np.full(N - 1, slew.scale), np.full(N - 1, -slew.scale)],
                               (np.r_[j, j], np.r_[nz + j + 1, nz + j])), shape=(N - 1, nvar))
            yield G, np.ones(N - 1)
            yield -G, np.ones(N - 1)

    # ------------------------------------------------------------------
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

    def _dynamics_pattern(self, N):
        """Row/column indices of the dynamics equality block (cached per N)."""
        if N in self._pattern:
            return self._pattern[N]
        nv = self.tracked.size
        nz = nv * N
        ident = np.arange(nz)
        blk = np.arange(1, N)  # row blocks with a previous-state term
        ii, jj = np.meshgrid(np.arange(nv), np.arange(nv), indexing="ij")
        a_rows = (blk[:, None, None] * nv + ii[None]).ravel()
        a_cols = ((blk[:, None, None] - 1) * nv + jj[None]).ravel()
        b_rows = np.arange(nz)
        b_cols = nz + np.repeat(np.arange(N), nv)
        rows = np.concatenate([ident, a_rows, b_rows])
        cols = np.concatenate([ident, a_cols, b_cols])
        self._pattern[N] = (rows, cols)
        return rows, cols

    def scaled_model(self, tf, N):
        """Scaled ZOH model ``z_{k+1} = As z_k + Bs u_k + bias`` of every state."""
        Ad, Bd = self.discretize(tf / N)
        D = self.state_scale
        As = (Ad * D[None, :]) / D[:, None]
        Bs = Bd * self.input_scale / D
        bias = -Bd * (self.coulomb or 0.0) / D
        return As, Bs, bias

    def _final_rows(self, As, Bs, bias, z0, zf, N, nvar, used=None):
        """Final values of the fixed states as ``F @ vars + h`` (scaled).

        Tracked states are the last block of state variables; condensed ones
        are ``E (As^N z0 + sum_k As^(N-1-k) (Bs u_k + bias))``.  Condensed
        conditions implied by the others are dropped (see
        :func:`implied_rows`).  Returns ``F``, ``h`` and the positions in
        ``fixed_final`` of the rows kept.
        """
        fixed = self.fixed_final
        nv = self.tracked.size
        nz = nv * N
        in_tracked = np.isin(fixed, self.tracked)
        keep = used
        used = np.arange(fixed.size)
        h = np.zeros(fixed.size)
        G = None
        if not in_tracked.all():
            G, h = condensed_final_response(As, Bs, bias, z0, N, fixed)
            if keep is None:
                used = self.kept_final_rows(G, h)
            else:  # the same rows as an earlier build (the derivative's moved LP)
                used = np.asarray(keep)
        ft = np.flatnonzero(in_tracked[used])
        position = np.searchsorted(self.tracked, fixed[used][ft])
        F = sp.csr_matrix((np.ones(ft.size), (ft, nz - nv + position)),
                          shape=(used.size, nvar))
        fc = np.flatnonzero(~in_tracked[used])
        if fc.size:
            rows = np.repeat(fc, N)
            cols = np.tile(nz + np.arange(N), fc.size)
            F = F + sp.csr_matrix((G[used][fc].ravel(), (rows, cols)), shape=(used.size, nvar))
        hu = h[used].copy()
        hu[ft] = 0.0
        return F, hu, used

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
        """Assemble the scaled LP at final time ``tf`` with ``N`` samples.

        ``final_rows`` forces the final conditions kept (by default those
        that :func:`implied_rows` does not drop).
        """
        V = self.tracked
        nv = V.size
        nz = nv * N
        nvar = nz + N + 2  # tracked states x_2..x_{N+1}, inputs, alpha, sigma (then e)
        As, Bs, bias = self.scaled_model(tf, N)
        D = self.state_scale
        z0 = self.x0 / D
        zf = self.xf / D
        Avv = As[np.ix_(V, V)]
        rows, cols = self._dynamics_pattern(N)
        data = np.concatenate([np.ones(nz), np.tile(-Avv.ravel(), N - 1), np.tile(-Bs[V], N)])
        b_dyn = np.tile(bias[V], N)
        b_dyn[:nv] += As[V] @ z0
        F, h, used = self._final_rows(As, Bs, bias, z0, zf, N, nvar, used=final_rows)
        final = final_conditions(self, used)
        box, delta = final.box, final.delta
        lb = np.full(nvar, -np.inf)
        ub = np.full(nvar, np.inf)
        lb[nz:nz + N], ub[nz:nz + N] = input_bounds(self, N)
        for row in sample_rows(self):  # one-state rows: bounds of its variables at 1..N-1
            if row.state is not None:
                low, high = row.state_bounds()
                idx = np.arange(N - 1) * nv + int(np.searchsorted(V, row.state))
                lb[idx] = np.maximum(lb[idx], low)
                ub[idx] = np.minimum(ub[idx], high)
        lb[nz + N + 1] = 0.0
        # elastic final-state rows: final - z0 - alpha (zf - z0) = e with |e| <= sigma + box.
        # The error e is a variable so that the (dense) condensed rows are equalities:
        # same central path as inequalities on the rows themselves, better-conditioned steps
        nf = final.states.size
        fr = np.arange(nf)
        ncol = nvar + nf
        Fc = F.tocoo()
        A_eq = _from_triplets([(rows, cols, data), (nz + Fc.row, Fc.col, Fc.data),
                               (nz + fr, np.full(nf, nz + N), -delta),
                               (nz + fr, nvar + fr, -np.ones(nf))], nz + nf, ncol)
        b_eq = np.concatenate([b_dyn, final.z0 - h])
        # |e| <= sigma + box: e - sigma <= box and -e - sigma <= box
        parts = [(np.r_[fr, fr], np.r_[np.full(nf, nz + N + 1), nvar + fr],
                  np.r_[-np.ones(nf), np.ones(nf)]),
                 (nf + np.r_[fr, fr], np.r_[np.full(nf, nz + N + 1), nvar + fr],
                  -np.ones(2 * nf))]
        b_ub = [box, box]
        cut = self._cut_rows(tf, N, nvar)
        if cut is not None:
            Cc = cut[0].tocoo()
            parts.append((2 * nf + Cc.row, Cc.col, Cc.data))
            b_ub.append(cut[1])
        b_ub = np.concatenate(b_ub)
        A_ub = _from_triplets(parts, b_ub.size, ncol)
        lb = np.concatenate([lb, np.full(nf, -np.inf)])
        ub = np.concatenate([ub, np.full(nf, np.inf)])
        c = np.zeros(nvar + nf)
        if exact:  # alpha = 1: the smallest slack sigma is 0 where the target is reachable
            lb[nz + N] = ub[nz + N] = 1.0
            c[nz + N + 1] = 1.0
        else:
            c[nz + N] = -1.0
            c[nz + N + 1] = ELASTIC_PENALTY
        return LinearProgram(c=c, A_eq=A_eq, b_eq=b_eq, A_ub=A_ub, b_ub=b_ub, lb=lb, ub=ub,
                             final_rows=used)

    def solve(self, tf, N, exact=False, derivative=False, solver=None, time_limit=None):
        """Solve the LP at ``tf``; return a :class:`SampledSolution`.

        ``derivative=True`` (reach form) also fills ``dphi_dtf``; ``solver``
        overrides the LP's backend for this solve; ``time_limit`` (s) stops
        HiGHS (a :class:`SolverError`).  The answer of
        :func:`ctrlfric._lp.policy.attempt`, as a solution or an exception;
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
        """The :class:`~ctrlfric._lp.condensed.CondensedLP` of this LP (made on first use;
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

    def solution(self, x, tf, N, exact, status="", iterations=0):
        """The :class:`SampledSolution` of the banded LP's variables ``x`` at ``tf``.

        Raises
        ------
        InfeasibleError
            Exact form with a slack ``sigma`` above ``EXACT_TOLERANCE`` (the
            target is missed); the error carries ``slack``.
        """
        return self.banded_outcome(x, tf, N, exact, status, iterations).result()

    def banded_outcome(self, x, tf, N, exact, status="", iterations=0, backend=""):
        """The :class:`~ctrlfric._lp.outcome.SolveOutcome` of the banded LP's variables
        ``x`` at ``tf`` (see :meth:`sampled_outcome`)."""
        nv = self.tracked.size
        nz = nv * N
        u = x[nz:nz + N]
        z = np.empty((self.plant.nstates, N + 1))
        z[:, 0] = self.x0 / self.state_scale
        z[self.tracked, 1:] = x[:nz].reshape(N, nv).T
        if self.condensed.size:
            As, Bs, bias = self.scaled_model(tf, N)
            z[self.condensed] = propagate(As, Bs, bias, z[:, 0], u)[self.condensed]
        return self.sampled_outcome(tf, N, exact, u, z, x[nz + N], x[nz + N + 1], status,
                                    iterations, backend)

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
        phi = 1.0 if exact else float(alpha - ELASTIC_PENALTY * sigma)
        solution = SampledSolution(tf=float(tf), num_samples=N, phi=phi, inputs=inputs,
                                   states=states, solver_status=status, iterations=iterations,
                                   backend=backend)
        return SolveOutcome(SOLVED, float(tf), solution=solution, backend=backend)

    def final_error(self, solution):
        """Largest scaled error of the fixed final states when the solution's inputs are
        propagated through the LP's discrete model (not its state variables)."""
        tf, N = solution.tf, solution.num_samples
        As, Bs, bias = self.scaled_model(tf, N)
        z = propagate(As, Bs, bias, self.x0 / self.state_scale, solution.inputs /
                      self.input_scale)
        fixed = self.fixed_final
        return float(np.max(np.abs(z[fixed, -1] - (self.xf / self.state_scale)[fixed])))

    def value_derivative(self, lp, out, tf, N):
        """``dphi/dt_f`` of the reach LP from its marginals (envelope theorem).

        ``phi = -c x*``; moving ``t_f`` changes the rows ``A x - b`` only, so
        ``dphi/dt_f = m_eq . dr_eq/dt_f + m_ub . dr_ub/dt_f`` at fixed ``x*``.
        """
        step = DERIVATIVE_STEP * tf
        moved = self.build(tf + step, N, final_rows=lp.final_rows)
        x = out.x
        d_eq = ((moved.A_eq @ x - moved.b_eq) - (lp.A_eq @ x - lp.b_eq)) / step
        d_ub = ((moved.A_ub @ x - moved.b_ub) - (lp.A_ub @ x - lp.b_ub)) / step
        return float(out.marginals_eq @ d_eq + out.marginals_ub @ d_ub)


def _from_triplets(parts, nrows, ncols):
    """CSR matrix of the COO parts ``(rows, cols, values)`` (one conversion, no stacking)."""
    rows, cols, vals = (np.concatenate([np.asarray(p[i]) for p in parts]) for i in range(3))
    return sp.csr_matrix((vals, (rows, cols)), shape=(nrows, ncols))


def tracked_states(A, velocity_index, also=()):
    """Split the states into those the velocity depends on and the others.

    Parameters
    ----------
    A : ndarray
        Continuous state matrix.
    velocity_index : int
        State whose trajectory is constrained (the frictional velocity).
    also : sequence of int, optional
        Further states whose trajectory is constrained (state bounds).

    Returns
    -------
    tracked, condensed : ndarray of int
        ``tracked``: the velocity state and every state that drives it,
        directly or through others (the closure of ``A``'s nonzero pattern);
        ``condensed``: the rest, which no tracked state depends on.

    Examples
    --------
    >>> import numpy as np
    >>> A = np.array([[0, 1, 0], [-1, 0, 0], [1, 0, -1]])
    >>> tracked_states(A, 1)
    (array([0, 1]), array([2]))
    """
    drives = np.asarray(A) != 0
    tracked = np.zeros(drives.shape[0], dtype=bool)
    tracked[velocity_index] = True
    tracked[list(also)] = True
    while True:
        grown = tracked | drives[tracked].any(axis=0)
        if (grown == tracked).all():
            break
        tracked = grown
    return np.flatnonzero(tracked), np.flatnonzero(~tracked)
