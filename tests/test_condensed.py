"""The condensed LP with generated rows (solver='auto') against the banded LP and
against independent propagation."""

import control as ct
import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy.linalg import expm
from test_property import cases

import ctrlfric as cf
import ctrlfric._lp.backends.dual_simplex as simplex
import ctrlfric._lp.condensed as condensed
from ctrlfric._lp.cuts import find_bound_cuts
from ctrlfric._lp.outcome import DEFERRED
from ctrlfric._lp.responses import impulse_responses
from ctrlfric._lp.sampled import RestToRestLP
from ctrlfric.exceptions import InfeasibleError
from ctrlfric.model.augmentation import augmentation_for
from ctrlfric.model.intersample import IntersampleGrid, expm_batch, fastest_period
from ctrlfric.model.manoeuvre import Manoeuvre
from ctrlfric.validation import parameter_names


def _paper_lp(d, positive, solver, **kw):
    ex = cf.paper.two_mass_example()
    m = Manoeuvre(ex.sys, cf.rigid_translation(ex.sys, d), 0, umax=ex.umax, umin=None,
                  friction=ex.friction, positive=positive)
    return RestToRestLP.for_manoeuvre(m, velocity_epsilon=1e-6, breakaway_margin=1e-6,
                                      solver=solver, tol=1e-10, exact_tol=1e-12, **kw)


def _final_state(lp, inputs, tf, N):
    """The inputs propagated step by step here (physical units), from the LP's start."""
    Ad, Bd = lp.discretize(tf / N)
    x = lp.x0.copy()
    for u in inputs:
        x = Ad @ x + Bd * (u - (lp.coulomb or 0.0))
    return x


def _achieved_reach(lp, sol, tf, N, kept):
    """``max_alpha alpha - rho max(|z_N - z_0 - alpha (z_f - z_0)| - box)^+`` of the
    solution's inputs, propagated step by step (scaled final states ``kept``)."""
    x = _final_state(lp, sol.inputs, tf, N)
    D, fixed = lp.state_scale, lp.fixed_final[kept]
    moved, delta = ((x - lp.x0) / D)[fixed], ((lp.xf - lp.x0) / D)[fixed]
    box = lp.final_box[kept]

    def value(alpha):
        miss = np.max(np.abs(moved - alpha * delta) - box)
        return alpha - lp.elastic_penalty * max(miss, 0.0)

    lo, hi = -10.0, 10.0 + 2 * abs(sol.phi)  # concave in alpha: golden-section search
    for _ in range(200):
        m1, m2 = lo + 0.382 * (hi - lo), hi - 0.382 * (hi - lo)
        lo, hi = (m1, hi) if value(m1) < value(m2) else (lo, m2)
    return value(0.5 * (lo + hi))


def _case_lp(case, solver):
    sys = case.sys()
    m = Manoeuvre(sys, cf.rigid_translation(sys, case.distance), 0, umax=case.umax,
                  umin=None, friction=case.friction, positive=case.positive)
    aug = augmentation_for(m, parameter_names(case.desensitize), None)
    return m, RestToRestLP.for_manoeuvre(m, aug, velocity_epsilon=1e-6, breakaway_margin=1e-6,
                                         solver=solver, tol=1e-10, exact_tol=1e-12)


def test_impulse_responses_and_batched_exponentials_match_step_by_step():
    rng = np.random.default_rng(3)
    A = np.eye(4) + 0.03 * rng.standard_normal((4, 4))
    v = rng.standard_normal(4)
    seq, p = [], v.copy()
    for _ in range(301):  # the independent recursion
        seq.append(p)
        p = A @ p
    np.testing.assert_allclose(impulse_responses(A, v, 301), seq, rtol=1e-11, atol=1e-13)
    M = 20 * rng.standard_normal((5, 5))
    taus = rng.uniform(0, 0.2, 30)
    for E, tau in zip(expm_batch(M, taus), taus, strict=True):
        ref = expm(M * tau)
        assert np.abs(E - ref).max() <= 1e-12 * np.abs(ref).max()


def test_a_solve_out_of_time_defers_without_handing_its_grid_over():
    # the time limit is the call's, not a failure of the grid's bases: a condensed solve
    # that HiGHS stops at the limit defers (the budget then says it is out of time), is
    # not retried from scratch with the whole limit again (a 50-mass design ran 5 s past
    # a 30 s budget so), and the grid stays condensed
    lp = _paper_lp(0.01, False, "auto")
    out = simplex.solve(lp, 0.2, 400, exact=True, time_limit=0.0)
    state = simplex.state_of(lp)
    assert out.status == DEFERRED
    assert 400 not in state.banded and state.failures.get(400, 0) == 0
    assert simplex.solve(lp, 0.2, 400, exact=True).solved  # with time, it solves


@pytest.mark.parametrize("n, dt", [(2, 1e-3), (20, 1.4e-3), (20, 0.1), (50, 1e-2)])
def test_intersample_rows_between_grid_points_match_the_matrix_exponential(n, dt):
    # rows_at (a table of rows carried through e^{M dt / K} and a Taylor remainder on the
    # row) against scipy's expm of [[A, B], [0, 0]] at each fraction, written here; with
    # fractions outside [0, 1] it takes the batched exponential
    rng = np.random.default_rng(n)
    sys = cf.mass_spring_chain(rng.uniform(0.5, 2.0, n), rng.uniform(2e3, 2e4, n - 1))
    A, B = np.asarray(sys.A, float), np.asarray(sys.B, float)[:, 0]
    grid = IntersampleGrid(A, B, velocity_index=n)
    aug = np.zeros((2 * n + 1, 2 * n + 1))
    aug[:2 * n, :2 * n], aug[:2 * n, 2 * n] = A, B
    for fractions in (np.r_[0.0, 1.0, rng.uniform(0, 1, 40)], [-0.25, 0.5, 1.5]):
        c, g = grid.rows_at(dt, fractions)
        for f, ci, gi in zip(fractions, c, g, strict=True):
            E = expm(aug * dt * f)[n]  # the velocity's row
            assert np.abs(ci - E[:2 * n]).max() <= 1e-11 * np.abs(E[:2 * n]).max()
            assert abs(gi - E[2 * n]) <= 1e-11 * max(abs(E[2 * n]), 1e-300) + 1e-300
    c, g = grid.rows(dt, 16)  # the interior grid points j / 16
    for j in (1, 8, 15):
        E = expm(aug * dt * j / 16)[n]
        assert np.abs(c[j - 1] - E[:2 * n]).max() <= 1e-11 * np.abs(E[:2 * n]).max()


@pytest.mark.parametrize("d, positive", [(0.1, False), (0.01, True), (0.01, False)])
def test_condensed_reach_value_and_slope_equal_the_banded_lp(d, positive):
    auto, banded = _paper_lp(d, positive, "auto"), _paper_lp(d, positive, "clarabel")
    tf0 = cf.design_rest_to_rest(cf.paper.two_mass_example().sys,
                                 cf.rigid_translation(cf.paper.two_mass_example().sys, d),
                                 umax=cf.paper.two_mass_example().umax,
                                 friction=cf.paper.two_mass_example().friction,
                                 positive=positive, num_samples=120, solver="clarabel").tf
    for tf in tf0 * np.array([0.999, 1.0001, 1.003]):
        a = auto.solve(tf, 120, derivative=True)
        b = banded.solve(tf, 120, derivative=True)
        assert a.backend == "highs-condensed" and b.backend == "clarabel"
        assert a.phi == pytest.approx(b.phi, abs=1e-8)
        assert a.dphi_dtf == pytest.approx(b.dphi_dtf, rel=1e-5)
    # the slope against a finite difference of the condensed value itself
    h = 1e-6 * tf0
    lo, hi = auto.solve(tf0 - h, 120), auto.solve(tf0 + h, 120)
    assert auto.solve(tf0, 120, derivative=True).dphi_dtf == pytest.approx(
        (hi.phi - lo.phi) / (2 * h), rel=1e-4)


def test_generated_rows_hold_at_every_sample_by_python_control_propagation():
    # Figure 9's positive design touches the velocity floor: rows are generated
    lp = _paper_lp(0.01, True, "auto")
    tf, N = 0.2291, 400
    sol = lp.solve(tf, N, exact=True)
    assert sol.backend == "highs-condensed"
    assert len(simplex.state_of(lp).working[N]) > 0  # rows were generated, not all given
    ex = cf.paper.two_mass_example()
    sysd = ct.sample_system(ct.ss(ex.sys.A, ex.sys.B, np.eye(4), 0), tf / N, method="zoh")
    u = np.r_[sol.inputs - ex.friction.coulomb, 0.0]  # the Coulomb bias while sliding
    x = ct.forced_response(sysd, U=u, X0=np.zeros(4)).states
    floor = lp.velocity_floor
    assert x[2, 1:N].min() >= floor * (1 - 1e-6)
    np.testing.assert_allclose(x[:, N], cf.rigid_translation(ex.sys, 0.01), atol=1e-12)


def test_relaxation_misses_every_row_until_rows_are_generated():
    # the same LP without generation (the rows in play frozen empty) violates the floor:
    # the check that generation answers is one a solution can fail
    lp = _paper_lp(0.01, True, "auto")
    cond = lp._condensed = condensed.CondensedLP(lp)
    (A, const, lower, upper), keys, used, model = cond.rows(0.2291, 400, [])
    assert not [k for k in keys if k[0] == "sample"]  # no sample row is given
    sol = lp.solve(0.2291, 400, exact=True)
    z = sol.states / lp.state_scale[:, None]
    play = simplex.state_of(lp).working[400]
    assert not cond.violated(z, 400, 1e-10, play)  # the answer meets every row ...
    relaxed = cond.violated(z, 400, -1e-3)  # ... and rows near the floor are there to add
    assert relaxed


def test_warm_start_gives_the_cold_solution():
    warm, cold = _paper_lp(0.01, True, "auto"), _paper_lp(0.01, True, "auto")
    warm.solve(0.2300, 400)
    warm.solve(0.2295, 400)
    a, b = warm.solve(0.22905, 400), cold.solve(0.22905, 400)
    assert a.phi == pytest.approx(b.phi, abs=1e-10)
    np.testing.assert_allclose(a.inputs, b.inputs, atol=1e-8 * 500)


def test_stuck_and_sliding_designs_equal_the_banded_ones():
    ex = cf.paper.two_mass_example()
    kw = dict(umax=ex.umax, friction=ex.friction, num_samples=400)
    for d in (0.001, 0.1):  # hundreds of floor rows in play, none
        res = cf.design_rest_to_rest(ex.sys, cf.rigid_translation(ex.sys, d), **kw)
        ref = cf.design_rest_to_rest(ex.sys, cf.rigid_translation(ex.sys, d), solver="clarabel",
                                     **kw)
        assert res.solver == "highs-condensed" and ref.solver == "clarabel"
        assert res.success and ref.success
        assert abs(res.tf - ref.tf) <= 2e-7 * ref.tf
        assert res.verification.linear_error <= 1e-12  # propagated independently


def test_row_limit_hands_the_grid_over(monkeypatch):
    monkeypatch.setattr(simplex, "MAX_ROW_FRACTION", 0.005)  # two rows at N = 400
    lp = _paper_lp(0.01, True, "auto")
    sol = lp.solve(0.2291, 400, exact=True)
    assert sol.backend == "clarabel" and 400 in simplex.state_of(lp).banded
    ref = _paper_lp(0.01, True, "clarabel").solve(0.2291, 400, exact=True)
    np.testing.assert_allclose(sol.inputs, ref.inputs, atol=1e-6 * 500)


@pytest.mark.parametrize("failure", ["iteration limit", "vertex off the bounds"])
def test_numerical_failure_hands_the_grid_over_for_good(monkeypatch, failure):
    # on an ill-conditioned grid (a speed limit of relative degree 3 held at every sample of
    # N = 1600) HiGHS stopped with status 'Unknown' after 0.5 s at every t_f of the search,
    # or its vertex, solved again, left the input bounds: the grid goes to the banded LP
    # at the second failure (the first LPs of a high-order plant's search, far below its
    # minimum time, fail where the later ones hold), not at every solve.  The failures are
    # forced here
    if failure == "iteration limit":
        monkeypatch.setattr(simplex, "ITERATION_LIMIT", 0.01)  # a few pivots
    else:  # and HiGHS's own vertex misses the target (CLIP_ABOVE < 0: it always does)
        monkeypatch.setattr(simplex, "_refine", lambda *args: None)
        monkeypatch.setattr(simplex, "CLIP_ABOVE", -1.0)
    loads = []
    load = simplex._load
    monkeypatch.setattr(simplex, "_load", lambda *a: loads.append(1) or load(*a))
    lp = _paper_lp(0.01, True, "auto")
    sol = lp.solve(0.2291, 400, exact=True)
    state = simplex.state_of(lp)
    assert sol.backend == "clarabel" and 400 not in state.banded and len(loads) == 1
    second = lp.solve(0.2291, 400, exact=True)
    assert second.backend == "clarabel" and 400 in state.banded and len(loads) == 2
    again = lp.solve(0.2292, 400, derivative=True)
    assert again.backend == "clarabel" and len(loads) == 2  # HiGHS not tried again
    ref = _paper_lp(0.01, True, "clarabel").solve(0.2291, 400, exact=True)
    np.testing.assert_allclose(sol.inputs, ref.inputs, atol=1e-6 * 500)


def test_an_unrefined_vertex_that_meets_the_target_stands(monkeypatch):
    # a 50-mass frictional chain's bases failed the refinement at most t_f of its search
    # while HiGHS's own vertices met the target to 3e-11 (its banded LPs took 25-40 s
    # each): the vertex stands where its inputs, propagated, meet the final state to
    # CLIP_ABOVE, and no failure is counted.  The refinement's failure is forced here; the
    # reference is the same vertex refined
    lp = _paper_lp(0.01, True, "auto")
    ref = _paper_lp(0.01, True, "auto").solve(0.2291, 400, exact=True)
    monkeypatch.setattr(simplex, "_refine", lambda *args: None)
    sol = lp.solve(0.2291, 400, exact=True)
    state = simplex.state_of(lp)
    assert sol.backend == "highs-condensed" and state.failures.get(400, 0) == 0
    tf, N = 0.2291, 400
    miss = _final_state(lp, sol.inputs, tf, N) - lp.xf  # the test's own propagation
    assert np.max(np.abs(miss) / lp.state_scale) <= simplex.CLIP_ABOVE
    assert sol.inputs.min() >= 0.0 and sol.inputs.max() <= 500.0  # positive, |u| <= umax
    np.testing.assert_allclose(sol.inputs, ref.inputs, atol=1e-7 * 500)


def test_a_reach_lp_far_from_the_root_keeps_highs_vertex(monkeypatch):
    # far from the root the search steps on phi alone: HiGHS's vertex answers, without a
    # failure; near phi = 1 (and for an exact LP that misses) the grid's failure counts
    monkeypatch.setattr(simplex, "_refine", lambda *args: None)
    monkeypatch.setattr(simplex, "CLIP_ABOVE", -1.0)
    lp = _paper_lp(0.01, True, "auto")
    far = lp.solve(0.5, 400, derivative=True)  # twice the minimum time: phi >> 1
    state = simplex.state_of(lp)
    assert far.backend == "highs-condensed" and far.phi > 1 + simplex.ESTIMATE_BEYOND
    assert state.failures.get(400, 0) == 0
    ref = _paper_lp(0.01, True, "clarabel").solve(0.5, 400, derivative=True)
    assert abs(far.phi - ref.phi) <= 1e-6 * abs(ref.phi)
    near = lp.solve(0.2291, 400, exact=True)
    assert near.backend == "clarabel" and state.failures[400] == 1


def test_infeasible_reach_is_reported_by_both_forms():
    # the breakaway force alone overshoots a tiny move in one long sample: no positive
    # velocity profile exists at this t_f in either form
    for solver in ("auto", "clarabel"):
        lp = _paper_lp(1e-6, True, solver)
        with pytest.raises(InfeasibleError):
            lp.solve(1e-4, 400, exact=True)


@settings(settings.get_profile("ci"), max_examples=20)
@given(cases(max_masses=3, samples=(40, 100)), st.floats(0.9, 1.6))
def test_random_chains_condensed_equals_banded(case, factor):
    # the reference: the banded LP by HiGHS's dual simplex (another formulation, a vertex;
    # Clarabel's interior point was seen to misjudge elastic reach values on these)
    manoeuvre, auto = _case_lp(case, "auto")
    _, banded = _case_lp(case, "highs")
    tf, N = factor * manoeuvre.time_scale, case.num_samples
    # sampled well enough for the input to shape every mode (else the design warns, and a
    # sample interval of 20 periods of a stiff mode makes A_d's entries 1e5: no 1e-9 left)
    assume(tf / N <= 0.5 * fastest_period(auto.plant.A))
    outcomes = []
    for lp in (auto, banded):
        try:
            outcomes.append(lp.solve(tf, N, derivative=True))
        except InfeasibleError:
            outcomes.append(None)
        except cf.SolverError:
            return  # the banded interior point failed here: nothing to compare
    a, b = outcomes
    assert (a is None) == (b is None)
    if a is None or a.backend != "highs-condensed":
        return  # (HiGHS gave up on the condensed form: the banded LP answered instead)
    # the reach value each input really achieves, propagated step by step here: the
    # condensed solution's is its reported value, and no lower than the reference's, to
    # rounding amplified by the model's growth max_k |A_d^k| (scaled) and the penalty
    # (on the final conditions the LPs keep: those implied by the others, to 1e-8 relative,
    # are dropped, as the banded LP drops them; a sensitivity's then misses by up to that)
    kept = auto._condensed.rows(tf, N, [])[2]
    achieved = [_achieved_reach(lp, sol, tf, N, kept) for lp, sol in ((auto, a), (banded, b))]
    As, power, growth = auto.scaled_model(tf, N)[0], np.eye(auto.plant.nstates), 1.0
    for _ in range(N):
        power = As @ power
        growth = max(growth, np.abs(power).sum(axis=1).max())
    tol = 1e-7 + auto.elastic_penalty * 1e-11 * growth
    assert a.phi == pytest.approx(achieved[0], abs=tol)
    assert achieved[0] >= achieved[1] - tol
    if a.phi < 1.01:
        return
    # well above the minimum time the exact LP reaches the target: propagated here, the
    # condensed design ends on it to rounding
    try:
        exact = auto.solve(tf, N, exact=True)
    except InfeasibleError:
        return  # (the elastic reach value misjudged a marginal case: nothing to check)
    x = _final_state(auto, exact.inputs, tf, N)
    fixed = auto.fixed_final
    miss = np.abs((x - auto.xf)[fixed] / auto.state_scale[fixed])
    assert miss[kept].max() <= 1e-12 * growth and miss.max() <= 1e-7


def _limited_paper_lp(factor, inline):
    """The paper plant's 0.1 m bipolar LP with its deflection and the second body's speed
    limited to ``factor`` times the unconstrained design's peaks (bench_constraints), and
    that design's t_f."""
    ex = cf.paper.two_mass_example()
    free = cf.design_rest_to_rest(ex.sys, cf.rigid_translation(ex.sys, 0.1), umax=ex.umax,
                                  friction=ex.friction, num_samples=200)
    stretch = factor * np.abs(free.states[1] - free.states[0]).max()
    speed = factor * np.abs(free.states[3]).max()
    bounds = [([-1, 1, 0, 0], -stretch, stretch), ([0, 0, 0, 1], -speed, speed)]
    lp = _paper_lp(0.1, False, "auto", state_bounds=bounds)
    lp.inline_bound_cuts = (200, 1.0) if inline else None
    return lp, bounds, free.tf


def _worst_excess(lp, sol, bounds, points=64):
    """Largest excess over any bound, in units of its scale ``max |c_i D_i|`` (a
    deflection's: the move length), of the LP's model (ZOH input less the Coulomb bias)
    propagated here on ``points`` steps per sample interval."""
    A, B = lp.plant.A, lp.plant.B
    n = A.shape[0]
    aug = np.zeros((n + 1, n + 1))
    aug[:n, :n], aug[:n, n] = A, B
    E = expm(aug * sol.tf / sol.num_samples / points)
    x, worst = lp.x0.copy(), -np.inf
    for u in sol.inputs:
        for _ in range(points):
            x = E[:n, :n] @ x + E[:n, n] * (u - lp.coulomb)
            for c, _, hi in bounds:
                scale = np.max(np.abs(np.asarray(c) * lp.state_scale))
                worst = max(worst, (abs(np.dot(c, x)) - hi) / scale)
    return worst


def test_state_bounds_hold_between_samples_by_cuts_of_the_same_solve():
    # binding limits: at the samples alone the ZOH input passes them between the samples;
    # the condensed LP adds those points as rows within the solve (the grid's cut set)
    lp, bounds, tf = _limited_paper_lp(0.5, inline=True)
    free, _, _ = _limited_paper_lp(0.5, inline=False)
    tf = 1.4 * tf  # above the limited minimum time (1.35 t_f at this factor)
    samples_only = free.solve(tf, 200, exact=True)
    assert _worst_excess(free, samples_only, bounds) > 1e-6  # the check can fail
    rounds = lp.inline_cut_rounds
    sol = lp.solve(tf, 200, exact=True)
    assert sol.backend == "highs-condensed" and lp.inline_cut_rounds > rounds
    assert len(lp.cuts[200].bounds) > 0
    # the stated accuracy, 1e-6 of the scale, on a grid 16 times the cuts' own
    assert _worst_excess(lp, sol, bounds, points=256) <= 1e-6
    assert find_bound_cuts(lp, sol) == []  # nothing left for the design's check
    x = _final_state(lp, sol.inputs, tf, 200)
    assert np.abs((x - lp.xf) / lp.state_scale).max() <= 1e-12


def test_slope_of_a_solve_that_added_cuts_matches_a_central_difference():
    # rows appended during the solve are differenced in their order in HiGHS
    lp, bounds, tf = _limited_paper_lp(0.5, inline=True)
    tf = 1.36 * tf
    rounds = lp.inline_cut_rounds
    sol = lp.solve(tf, 200, derivative=True)
    assert lp.inline_cut_rounds > rounds and sol.backend == "highs-condensed"
    lp.inline_bound_cuts = None  # the same rows from here on
    h = 1e-6 * tf
    lo, hi = lp.solve(tf - h, 200), lp.solve(tf + h, 200)
    assert sol.dphi_dtf == pytest.approx((hi.phi - lo.phi) / (2 * h), rel=1e-4)
