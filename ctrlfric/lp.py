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

The paper condenses the states away (Eqs. 7 and 12).  Here the states stay as
variables: the constraint matrix is then banded and sparse, the velocity
constraints become simple bounds, and an interior-point solver's work grows
linearly with ``N``.  The two forms have the same feasible inputs.

Scaling: positions are divided by the manoeuvre length ``L``, velocities by
``L / T`` (``T`` a time scale of the manoeuvre) and inputs by ``max|u|``, so
that every row is of order one and an absolute solver tolerance means the same
relative accuracy for a 1 mm and a 1 m move.

To search the minimum ``t_f`` the program is solved in *reach* form: maximise
the fraction ``alpha`` of the manoeuvre that can be completed, with an elastic
slack ``sigma`` on the final state so that every ``t_f`` gives an answer.  Its
value ``phi(t_f) = alpha - rho * sigma`` rises through 1 at the minimum time.
The *exact* form fixes ``alpha = 1`` and ``sigma = 0``: the paper's LP.
"""

from dataclasses import dataclass

import control as ct
import numpy as np
import scipy.sparse as sp

from .exceptions import InfeasibleError, SolverError
from .lpsolvers import LinearProgram, solve_lp

__all__ = ["RestToRestLP", "SampledSolution"]

ELASTIC_PENALTY = 1e3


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
    """

    tf: float
    num_samples: int
    phi: float
    inputs: np.ndarray
    states: np.ndarray
    solver_status: str
    iterations: int


class RestToRestLP:
    """Builder and solver of the sampled LP for one manoeuvre.

    Parameters
    ----------
    plant : FrictionalPlant
        Continuous plant (see :func:`ctrlfric.plant.frictional_plant`).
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
        LP backend and its absolute tolerance (see :mod:`ctrlfric.lpsolvers`).
    free_final : sequence of int, optional
        States whose final value is left free (see
        :attr:`ctrlfric.sensitivity.SensitivityModel.free_final`).
    final_tolerance : ndarray, optional
        Per-state half-width of the final box, in scaled units (0: exact,
        the default); used by the range-robust design.
    state_scale : callable, optional
        ``state_scale(L, L / T)`` returns the scale of every state; default:
        ``L`` for positions and ``L / T`` for velocities of a mechanical
        plant, ``L`` for every state otherwise.
    """

    def __init__(self, plant, initial_state, final_state, umin, umax, *, coulomb=None,
                 static=None, time_scale, velocity_epsilon, breakaway_margin,
                 solver="clarabel", tol=1e-9, state_scale=None, free_final=(),
                 final_tolerance=None):
        self.plant = plant
        self.x0 = np.asarray(initial_state, float)
        self.xf = np.asarray(final_state, float)
        self.umin, self.umax = float(umin), float(umax)
        self.coulomb = coulomb
        self.static = static
        self.solver, self.tol = solver, tol
        nx = plant.nstates
        self.input_scale = max(abs(self.umin), abs(self.umax))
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
        self.breakaway = None
        v0 = self.x0[plant.velocity_index]
        if self.frictional and v0 == 0.0:
            spring0 = plant.applied_force(self.x0, 0.0)
            self.breakaway = static + breakaway_margin * self.input_scale - spring0
            if self.breakaway > self.umax:
                raise InfeasibleError(
                    f"the first input must exceed {self.breakaway:g} to break the "
                    f"frictional body away (Eq. 11), above umax = {self.umax:g}; raise umax")
        self._continuous = ct.ss(plant.A, plant.B[:, None], np.eye(nx), np.zeros((nx, 1)))
        self._pattern = {}

    # ------------------------------------------------------------------
    def discretize(self, dt):
        """ZOH matrices ``(A_d, B_d)`` for step ``dt`` (Eq. 4), via python-control."""
        sysd = ct.sample_system(self._continuous, dt, method="zoh")
        return np.asarray(sysd.A), np.asarray(sysd.B).ravel()

    def _dynamics_pattern(self, N):
        """Row/column indices of the dynamics equality block (cached per N)."""
        if N in self._pattern:
            return self._pattern[N]
        nx = self.plant.nstates
        nz = nx * N
        ident = np.arange(nz)
        blk = np.arange(1, N)  # row blocks with a previous-state term
        ii, jj = np.meshgrid(np.arange(nx), np.arange(nx), indexing="ij")
        a_rows = (blk[:, None, None] * nx + ii[None]).ravel()
        a_cols = ((blk[:, None, None] - 1) * nx + jj[None]).ravel()
        b_rows = np.arange(nz)
        b_cols = nz + np.repeat(np.arange(N), nx)
        rows = np.concatenate([ident, a_rows, b_rows])
        cols = np.concatenate([ident, a_cols, b_cols])
        self._pattern[N] = (rows, cols)
        return rows, cols

    def build(self, tf, N, exact=False):
        """Assemble the scaled LP at final time ``tf`` with ``N`` samples."""
        plant = self.plant
        nx = plant.nstates
        nz = nx * N
        nvar = nz + N + 2  # states x_2..x_{N+1}, inputs, alpha, sigma
        Ad, Bd = self.discretize(tf / N)
        D = self.state_scale
        As = (Ad * D[None, :]) / D[:, None]
        Bs = Bd * self.input_scale / D
        bias = -Bd * (self.coulomb or 0.0) / D
        z0 = self.x0 / D
        zf = self.xf / D
        rows, cols = self._dynamics_pattern(N)
        data = np.concatenate([np.ones(nz), np.tile(-As.ravel(), N - 1), np.tile(-Bs, N)])
        A_dyn = sp.csr_matrix((data, (rows, cols)), shape=(nz, nvar))
        b_dyn = np.tile(bias, N)
        b_dyn[:nx] += As @ z0
        # elastic final-state rows: |z_{N+1} - z0 - alpha (zf - z0)| <= sigma
        fixed = self.fixed_final
        delta = (zf - z0)[fixed]
        nf = fixed.size
        fr = np.arange(nf)
        last = nz - nx + fixed
        A_fin = sp.csr_matrix(
            (np.concatenate([np.ones(nf), -delta, -np.ones(nf)]),
             (np.concatenate([fr, fr, fr]),
              np.concatenate([last, np.full(nf, nz + N), np.full(nf, nz + N + 1)]))),
            shape=(nf, nvar))
        sig = sp.csr_matrix((-np.ones(nf), (fr, np.full(nf, nz + N + 1))), shape=(nf, nvar))
        A_ub = sp.vstack([A_fin, -A_fin + 2 * sig], format="csr")
        box = self.final_box
        b_ub = np.concatenate([z0[fixed] + box, -z0[fixed] + box])
        lb = np.full(nvar, -np.inf)
        ub = np.full(nvar, np.inf)
        lb[nz:nz + N] = self.umin / self.input_scale
        ub[nz:nz + N] = self.umax / self.input_scale
        if self.frictional:
            vel = plant.velocity_index
            lb[np.arange(N - 1) * nx + vel] = self.velocity_floor / D[vel]
            if self.breakaway is not None:
                lb[nz] = max(lb[nz], self.breakaway / self.input_scale)
        lb[nz + N + 1] = 0.0
        c = np.zeros(nvar)
        if exact:
            lb[last], ub[last] = zf[fixed] - box, zf[fixed] + box
            lb[nz + N] = ub[nz + N] = 1.0
            ub[nz + N + 1] = 0.0
        else:
            c[nz + N] = -1.0
            c[nz + N + 1] = ELASTIC_PENALTY
        return LinearProgram(c=c, A_eq=A_dyn, b_eq=b_dyn, A_ub=A_ub, b_ub=b_ub, lb=lb, ub=ub)

    def solve(self, tf, N, exact=False):
        """Solve the LP at ``tf``; return a :class:`SampledSolution`.

        Raises
        ------
        InfeasibleError
            The exact LP has no solution at ``tf``, or the reach LP cannot keep
            the velocity positive at all.
        SolverError
            The solver failed (numerical trouble).
        """
        lp = self.build(tf, N, exact=exact)
        out = solve_lp(lp, self.solver, self.tol, polish=exact)
        if out.status == "infeasible":
            what = "reach the final state" if exact else "keep the frictional velocity positive"
            raise InfeasibleError(f"the sampled LP cannot {what} at t_f = {tf:.6g} s "
                                  f"with N = {N} ({out.message})")
        if out.status != "optimal":
            raise SolverError(f"the LP solver {self.solver!r} failed at t_f = {tf:.6g} s, "
                              f"N = {N}: {out.message}; try solver='highs' or more samples")
        nx = self.plant.nstates
        nz = nx * N
        z = out.x[:nz].reshape(N, nx).T
        states = np.column_stack([self.x0, z * self.state_scale[:, None]])
        inputs = out.x[nz:nz + N] * self.input_scale
        phi = 1.0 if exact else float(out.x[nz + N] - ELASTIC_PENALTY * out.x[nz + N + 1])
        return SampledSolution(tf=float(tf), num_samples=N, phi=phi, inputs=inputs,
                               states=states, solver_status=out.message,
                               iterations=out.iterations)
