"""Condensed HiGHS: the dual simplex on the condensed form, with row generation.

The backend of ``solver='auto'``: ``ctrlfric._lp.condensed.CondensedLP``
writes the rows (final conditions, cuts, slew rate, knot continuity and the
sample rows in play); HiGHS's dual simplex (:mod:`highspy`) solves each LP
warm from the basis of the previous LP on the same grid, the sample rows the
solution violates are added within the same solve until none is, and, near
the minimum time, so are the state-bound points between samples
(``ctrlfric._lp.cuts.bound_cuts``).  A relaxation's optimum that meets
every row is the optimum of the whole LP, and a relaxation's reach value
bounds the whole LP's from above.

The backend *defers* (the policy solves the banded form instead,
``ctrlfric._lp.policy``) when HiGHS calls the LP infeasible (the banded
LP decides: HiGHS was seen to claim it wrongly on an ill-conditioned chain),
and hands the grid to the banded form for good when HiGHS fails numerically
or stops at its iteration limit, when its vertex, solved again from the rows,
leaves the bounds (unless HiGHS's own vertex answers well enough:
:func:`_unrefined_stands`), or when more than ``MAX_ROW_FRACTION``
of the sample rows are in play (on a fine grid with a state bound held at every
sample of an arc, the bases are ill-conditioned at every ``t_f``).

The solution is a vertex, and the basic columns are solved once more from
the rows themselves (:func:`_refine`), so the inputs, propagated through the
LP's discrete model, meet the rows to rounding (the simplex's own tolerance,
1e-10 on the scaled rows, is the smallest HiGHS accepts).
"""

import time
from dataclasses import dataclass, field

import highspy
import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import splu

from ..outcome import DEFERRED, SolveOutcome
from ..rows import reach_derivative
from .highs import HIGHS_MIN_TOL

__all__ = ["NAME", "SimplexState", "solve", "solve_form", "state_of"]

NAME = "highs-condensed"


@dataclass
class SimplexState:
    """What the dual simplex keeps between the LPs of one design, per sample count ``N``.

    Attributes
    ----------
    working : dict of set
        The sample rows in play, as ``(kind, k)`` (kind -1 the velocity floor, ``b >= 0``
        state bound ``b``; ``ctrlfric._lp.rows.sample_rows``).
    bases : dict
        ``(column status, row status by row key, basic count)`` of the last basis.
    banded : set of int
        Grids handed to the banded form for good.
    failures : dict
        Failed solves per grid (:func:`_hand_over`).
    inline_rounds : int
        Rounds of state-bound cuts added within the solves.
    """

    working: dict = field(default_factory=dict)
    bases: dict = field(default_factory=dict)
    banded: set = field(default_factory=set)
    failures: dict = field(default_factory=dict)
    inline_rounds: int = 0


def state_of(lp):
    """The dual simplex's :class:`SimplexState` of ``lp`` (made on first use)."""
    return lp.solver_state(NAME, SimplexState)

#: rows in play above which a grid is handed to the banded interior-point LP, as a
#: fraction of the sample rows there are (N - 1 of every kind: the velocity floor, each
#: state bound).  Rows hold at most K + n entries, so even all of them keep the simplex
#: faster than the banded LP (measured: benchmarks/results/engine_measurements_*.txt)
MAX_ROW_FRACTION = 1.0
#: rounds of row generation in one solve before the grid is handed over (sample rows
#: and, near the minimum time, state-bound cuts: 7 rounds at most on bench_constraints)
MAX_GENERATION_ROUNDS = 16
#: simplex pivots per column and row of a loaded LP above which HiGHS stops (and the
#: grid goes to the banded LP): 1.0 at most on bench_constraints, N = 200 to 1600
ITERATION_LIMIT = 4
#: failed solves (iteration limit, a vertex outside the bounds) that hand a grid over
MAX_GRID_FAILURES = 2
#: a refined vertex outside its bounds by up to this (scaled) is clipped to them: the
#: design's states are propagated from the inputs, and its final error is checked (and
#: the vertex solved again banded where it exceeds ``policy.RESOLVE_ABOVE``); further out,
#: the basis holds only within HiGHS's tolerance and the grid goes to the banded LP
CLIP_ABOVE = 1e-7
#: a reach LP whose value ``phi`` is farther than this from 1 keeps HiGHS's vertex where
#: the refined one leaves the bounds (:func:`_unrefined_stands`)
ESTIMATE_BEYOND = 0.1


def _seed(state, N):
    """Rows in play on a new grid ``N``: the images of the next coarser grid's
    rows that are active in its last basis.

    A row at coarse sample ``k`` maps to the nearest fine sample, and a run
    of consecutive coarse rows to the whole fine run between them (a stuck
    or touching phase keeps its length in time).  Rows in play there but
    inactive (a limit touched at some other t_f) are left to be generated
    again: on bench_constraints they made the first fine LP up to twice as
    large.  A coarser grid handed to the banded LP gives no rows (this grid
    starts from none: the coarse grid's bases were seen to fail where the fine
    grid's hold, on a 10-mass chain).
    """
    coarser = [n for n in state.working if n < N and n not in state.banded]
    if not coarser:
        return set()
    Nc = max(coarser)
    rows, ratio = state.working[Nc], N / Nc
    basis = state.bases.get(Nc)
    if basis is not None:  # the rows active in its last basis (inactive ones only bloat)
        basic = highspy.HighsBasisStatus.kBasic
        rows = {key for key in rows if basis[1].get(("sample",) + key, basic) != basic}
    seed = set()
    for kind, k in rows:
        first = int(round(k * ratio))
        last = int(round((k + 1) * ratio)) if (kind, k + 1) in rows else first
        seed.update((kind, j) for j in range(max(first, 1), min(last, N - 1) + 1))
    return seed


def solve_form(form, state, tf, N, exact=False, derivative=False, time_limit=None):
    """Solve the condensed LP at ``tf`` with row generation.

    Returns
    -------
    (status, w, alpha, sigma, z, iterations, dphi_dtf, bounds_checked) or None
        ``status`` 'optimal'; ``w`` the scaled inputs; ``z`` the scaled
        states at the samples (propagated from ``w``); ``dphi_dtf`` when
        asked for (reach form); ``bounds_checked``: the state bounds were
        checked between the samples on this solution (before its vertex
        was solved again, which moves it by rounding) and hold.  None when
        the banded LP is to answer: HiGHS found the LP infeasible or
        failed, its vertex left the bounds, or too many rows are in play
        (the grid is then handed over for good).
    """
    if N in state.banded:
        return None
    limit = MAX_ROW_FRACTION * (N - 1) * len(form.sample_kinds())
    if N not in state.working:
        seed = _seed(state, N)
        if len(seed) > limit:
            state.banded.add(N)
            return None
        state.working[N] = seed
    lp = form.lp
    tol = max(lp.exact_tol if exact else lp.tol, HIGHS_MIN_TOL)
    play = state.working[N]
    keys = sorted(play)
    (A, const, lower, upper), row_keys, used, model = form.rows(tf, N, keys)
    _, _, ia, isg, ncol = form.layout(N)
    c, lb, ub = form.columns(N, exact)
    deadline = None if time_limit is None else time.perf_counter() + time_limit
    h = _load(A, const, lower, upper, c, lb, ub, tol, time_limit)
    # a run from scratch is one that neither starts from a basis nor has rows added
    cold = not _warm_start(form, state, h, N, row_keys, lb, ub)
    iterations = 0
    for _ in range(MAX_GENERATION_ROUNDS):
        _run(h, deadline)
        iterations += int(h.getInfo().simplex_iteration_count)
        status = h.getModelStatus()
        if status not in (highspy.HighsModelStatus.kOptimal,
                          highspy.HighsModelStatus.kInfeasible,
                          highspy.HighsModelStatus.kTimeLimit) and not cold:
            # HiGHS gave up from the warm basis (status 'Unknown' seen after rows were
            # added on a badly scaled chain): once more from scratch with these rows
            cold = True
            h = _load(A, const, lower, upper, c, lb, ub, tol, time_limit)
            _run(h, deadline)
            iterations += int(h.getInfo().simplex_iteration_count)
            status = h.getModelStatus()
        if status == highspy.HighsModelStatus.kTimeLimit:
            # the call's time is spent (not a failure of the grid): the budget says so
            return None
        if status == highspy.HighsModelStatus.kInfeasible:
            # an infeasible claim is rare (the rows are elastic but for the sample
            # rows) and HiGHS was seen to make it wrongly on an ill-conditioned chain
            # (a six-mass chain the reference LP solves): the banded LP decides
            return None
        if status == highspy.HighsModelStatus.kSolveError:
            # a numerical failure from scratch: this LP goes to the banded form, the grid
            # stays (far below the minimum time the reach LP of a 20-mass chain is nearly
            # degenerate and failed, while the LPs near the minimum solved in 0.1 s)
            return None
        if status != highspy.HighsModelStatus.kOptimal:
            # the iteration limit (or another stop): this grid's bases are
            # ill-conditioned (a state bound of relative degree 3 held at every sample of
            # N = 1600, whose sampled inverse grows by 3.7 a sample: 0.5 s a failed solve,
            # an exact one ran 49,000 pivots): banded for good at the second time
            return _hand_over(state, N)
        cold = False  # rows are added below: a failure after them is retried
        x = np.asarray(h.getSolution().col_value)
        z = model.states(x[:N])
        new = form.violated(z, N, tol, play)
        cuts = form.bound_cuts_of(x, z, tf, N, tol, exact)
        checked, cuts = cuts is not None, cuts or []
        if not (new or cuts):
            break
        if len(play) + len(new) > limit:
            state.banded.add(N)
            return None
        added = []
        if new:
            play.update(new)
            added.append((form.sample_rows(new, model, N), [("sample",) + k for k in new]))
        if cuts:  # cuts only remove inputs: the LP's earlier answers stay bounds
            lp.add_cuts(N, tf / N, bounds=cuts)
            state.inline_rounds += 1
            *terms, names = lp.bound_cut_terms(tf, N, cuts)
            added.append((form.cut_rows(model, N, *terms), [("cut",) + k for k in names]))
        for (r, cc, v, cn, lo, hi), new_keys in added:
            m = len(new_keys)
            lo, hi = (np.broadcast_to(np.asarray(b, float), (m,)) for b in (lo, hi))
            block = sp.csr_matrix((v, (r, cc)), shape=(m, ncol))
            h.addRows(m, lo - cn, hi - cn, block.nnz, block.indptr[:-1], block.indices,
                      block.data)
            row_keys += new_keys
            A = sp.vstack([A, block], format="csr")
            const, lower, upper = np.r_[const, cn], np.r_[lower, lo], np.r_[upper, hi]
    else:
        state.banded.add(N)
        return None
    basis = h.getBasis()
    _keep_basis(state, basis, N, row_keys)
    # the rows met to rounding: the continuity rows, held to the simplex's tolerance,
    # would otherwise let the knots drift from the propagated inputs (1e-7 seen).  A
    # basis whose vertex leaves the bounds was accepted by HiGHS only within its
    # tolerance (an ill-conditioned chain, 6e-4 seen): the banded LP answers instead
    refined = _refine(basis, A, const, lower, upper, x, lb, ub, tol)
    x = np.clip(x, lb, ub) if refined is None else refined
    z = model.states(x[:N])
    if refined is None and not _unrefined_stands(form, x, z, N, exact):
        # so will the bases at the next t_f be: banded for good at the second
        return _hand_over(state, N)
    dphi = None
    if derivative and not exact:
        y = np.asarray(h.getSolution().row_dual)
        dphi = reach_derivative(y, lambda step: form.drift(tf, step, N, x, model, row_keys),
                                tf)
    return "optimal", x[:N], x[ia], x[isg], z, iterations, dphi, checked


def _unrefined_stands(form, x, z, N, exact):
    """Whether HiGHS's own vertex ``x`` (clipped to the bounds; ``z`` its scaled states,
    propagated) may answer where the refined one leaves them.

    A reach LP far from the root (``phi`` farther than ``ESTIMATE_BEYOND`` from 1):
    the search steps on its value and slope alone, and takes cuts only near 1.  An
    exact LP whose inputs, propagated, meet the fixed final states to ``CLIP_ABOVE``
    (scaled): the design's own checks follow (the vertex re-solve of
    ``ctrlfric._lp.policy``, the verification).  A 50-mass frictional chain's bases
    failed the refinement at most ``t_f`` of its search while HiGHS's vertices met
    the target to 3e-11; its banded LPs took 25-40 s each.
    """
    lp = form.lp
    _, _, ia, isg, _ = form.layout(N)
    if not exact:
        return abs(x[ia] - lp.elastic_penalty * x[isg] - 1.0) > ESTIMATE_BEYOND
    fixed = lp.fixed_final
    return float(np.max(np.abs(z[fixed, -1] - (lp.xf / lp.state_scale)[fixed]))) <= CLIP_ABOVE


def _run(h, deadline):
    """``h.run()`` within what is left before ``deadline`` (each run of the row
    generation would otherwise get the whole limit again)."""
    if deadline is not None:
        h.setOptionValue("time_limit", max(deadline - time.perf_counter(), 1e-3))
    h.run()


def _hand_over(state, N):
    """A failure of the grid's bases: the grid goes to the banded LP at its
    ``MAX_GRID_FAILURES``-th (the first LPs of a search, far below the minimum time,
    fail on high-order plants where those near it hold).  Returns None."""
    state.failures[N] = state.failures.get(N, 0) + 1
    if state.failures[N] >= MAX_GRID_FAILURES:
        state.banded.add(N)
    return None


def _keep_basis(state, basis, N, row_keys):
    cols, rows = list(basis.col_status), list(basis.row_status)
    kBasic = highspy.HighsBasisStatus.kBasic
    basic = cols.count(kBasic) + rows.count(kBasic)
    state.bases[N] = (cols, dict(zip(row_keys, rows, strict=True)), basic)

def _warm_start(form, state, h, N, row_keys, lb, ub):
    """Start from the last basis on grid ``N`` (rows new since then basic); True
    where it did."""
    prior = state.bases.get(N)
    if prior is None:
        return False
    status = highspy.HighsBasisStatus
    cols, rows, basic = prior
    row_status = [rows.get(key, status.kBasic) for key in row_keys]
    kept = sum(key in rows for key in row_keys)
    new_rows = len(row_keys) - kept
    if kept != len(rows) or basic + new_rows != len(row_keys):
        # rows dropped since (the final conditions kept changed, or breakaway rows
        # became sliding ones): cold
        return False
    # a row keeps its kind of bounds, an input its box: only alpha's change (free in
    # the reach form, fixed at 1 in the exact one)
    col_status = list(cols)
    ia = form.layout(N)[2]
    col_status[ia] = _nonbasic_at(col_status[ia], lb[ia], ub[ia])
    basis = highspy.HighsBasis()
    basis.col_status, basis.row_status = col_status, row_status
    basis.valid = True
    h.setBasis(basis)
    return True



def _load(A, const, lower, upper, c, lb, ub, tol, time_limit):
    """A HiGHS instance holding ``min c.x`` over ``lower <= A x + const <= upper`` and
    ``lb <= x <= ub`` (no presolve, no scaling: the rows are scaled already)."""
    h = _highs()
    h.setOptionValue("presolve", "off")
    h.setOptionValue("threads", 1)  # sweeps run designs in parallel processes
    h.setOptionValue("simplex_scale_strategy", 0)
    # Devex pricing: less simplex time than HiGHS's default (steepest edge) on the
    # constrained designs of bench_constraints, the same on the paper's (measured:
    # benchmarks/results/engine_measurements_*.txt)
    h.setOptionValue("simplex_dual_edge_weight_strategy", 1)
    # a struggling simplex stops instead of running on (tens of thousands of pivots were
    # seen on an ill-conditioned grid): no solve of bench_constraints needs more than 1.0
    # a column and row
    h.setOptionValue("simplex_iteration_limit", int(ITERATION_LIMIT * (c.size + A.shape[0])))
    h.setOptionValue("primal_feasibility_tolerance", tol)
    h.setOptionValue("dual_feasibility_tolerance", tol)
    if time_limit is not None:
        h.setOptionValue("time_limit", float(time_limit))
    _pass_model(h, A, lower - const, upper - const, c, lb, ub)
    return h


def _pass_model(h, A, row_lower, row_upper, c, lb, ub):
    """Hand HiGHS the LP as arrays (a quarter of the time of filling a ``HighsLp`` field
    by field, which is the fallback; measured: benchmarks/results/engine_measurements_*)."""
    rowwise = highspy.MatrixFormat.kRowwise
    try:
        status = h.passModel(c.size, A.shape[0], A.nnz, int(rowwise),
                             int(highspy.ObjSense.kMinimize), 0.0, c, lb, ub, row_lower,
                             row_upper, A.indptr, A.indices, A.data, np.zeros(c.size, np.int32))
        if status == highspy.HighsStatus.kOk:
            return
    except TypeError:  # a highspy without the array form
        pass
    model = highspy.HighsLp()
    model.num_col_, model.num_row_ = c.size, A.shape[0]
    model.col_cost_, model.col_lower_, model.col_upper_ = c, lb, ub
    model.row_lower_, model.row_upper_ = row_lower, row_upper
    model.a_matrix_.format_ = rowwise
    model.a_matrix_.start_ = A.indptr
    model.a_matrix_.index_ = A.indices
    model.a_matrix_.value_ = A.data
    h.passModel(model)


def _refine(basis, A, const, lower, upper, x, lb, ub, tol):
    """The vertex of HiGHS's final basis, solved again from the rows themselves.

    HiGHS updates its primal values through the pivots and accepts them
    within its feasibility tolerance (at ``N`` in the thousands a final
    row was seen 9e-10 off).  The vertex is where the nonbasic rows sit on
    their bounds and the nonbasic columns on theirs: one sparse solve for
    the basic columns puts the rows there to rounding.  The step is kept
    only where it stays within the bounds.

    Returns
    -------
    ndarray or None
        The refined columns; None when the basis's vertex is singular or
        leaves the bounds (HiGHS's answer holds only within its tolerance).
    """
    status = highspy.HighsBasisStatus
    col_status = np.array([int(s) for s in basis.col_status])
    row_status = np.array([int(s) for s in basis.row_status])
    cols = np.flatnonzero(col_status == int(status.kBasic))
    at_lower = row_status == int(status.kLower)
    at_upper = row_status == int(status.kUpper)
    rows = np.flatnonzero(at_lower | at_upper)
    if not (cols.size and rows.size):
        return x  # a vertex of bounds alone: nothing to solve
    if cols.size != rows.size:
        return None
    target = np.where(at_lower[rows], lower[rows], upper[rows])
    residual = target - (A[rows] @ x + const[rows])
    try:
        step = splu(sp.csc_matrix(A[rows][:, cols])).solve(residual)
    except RuntimeError:  # singular
        return None
    refined = x.copy()
    refined[cols] += step
    fixed = lb == ub
    refined[fixed] = lb[fixed]
    if not np.all(np.isfinite(refined)):
        return None
    outside = max(float(np.max(lb - refined)), float(np.max(refined - ub)), 0.0)
    if outside > CLIP_ABOVE:
        return None
    # a vertex a hair outside the box (HiGHS's tolerance is relative to its own steps):
    # the inputs are clipped, and the states are propagated from them in any case
    return np.clip(refined, lb, ub) if outside > tol else refined


def _highs():
    """A silent HiGHS instance.

    The core object of :mod:`highspy`, without the Python wrapper's callback
    machinery: the wrapper prints HiGHS's banner on stdout the first time
    (at the C level, past any redirection), which would land in a user's
    notebook or CLI output.
    """
    try:
        from highspy._core import _Highs as Highs
    except ImportError:  # a highspy without that layout: its public class
        from highspy import Highs
    h = Highs()
    h.setOptionValue("output_flag", False)
    return h


def _nonbasic_at(state, lower, upper):
    """A basis status made consistent with the bounds (a nonbasic one at a finite bound)."""
    status = highspy.HighsBasisStatus
    if state == status.kBasic:
        return state
    if state == status.kUpper and np.isfinite(upper):
        return state
    if state == status.kLower and np.isfinite(lower):
        return state
    if np.isfinite(lower):
        return status.kLower
    if np.isfinite(upper):
        return status.kUpper
    return status.kZero


def solve(lp, tf, N, *, exact=False, derivative=False, time_limit=None):
    """The LP of ``lp`` at ``tf`` in condensed form by HiGHS's dual simplex.

    Returns
    -------
    SolveOutcome
        Deferred where the banded form is to answer (see the module notes).
    """
    out = solve_form(lp.condensed_form, state_of(lp), tf, N, exact=exact,
                     derivative=derivative, time_limit=time_limit)
    if out is None:
        return SolveOutcome(DEFERRED, float(tf), backend=NAME,
                            message="the condensed LP hands this grid to the banded one")
    _, w, alpha, sigma, z, iterations, dphi, checked = out
    outcome = lp.sampled_outcome(tf, N, exact, w, z, alpha, sigma, "HiGHS: optimal",
                                 iterations, backend=NAME)
    if outcome.solved:
        outcome.solution.dphi_dtf, outcome.solution.bounds_checked = dphi, checked
    return outcome
