"""The sampled LP's machinery: condensed rows, implied rows, derivative, search."""

import numpy as np
import pytest

import ctrlfric as cf
from ctrlfric._lp.backends import SolverCache, solve_lp
from ctrlfric._lp.sampled import RestToRestLP, condensed_final_response, implied_rows, propagate
from ctrlfric._lp.search import minimum_time


def _desensitized_lp(condense, d=0.1):
    ex = cf.paper.two_mass_example()
    aug = cf.augment_sensitivity(ex.sys, "k")
    xf = cf.rigid_translation(ex.sys, d)
    return RestToRestLP(aug.plant, aug.extend(0 * xf), aug.extend(xf), -500, 500,
                        coulomb=ex.friction.coulomb, static=ex.friction.static,
                        time_scale=0.3, velocity_epsilon=1e-6, breakaway_margin=1e-6,
                        state_scale=aug.state_scale, free_final=aug.free_final,
                        tol=1e-10, condense=condense)


def test_condensed_response_matches_step_by_step_propagation():
    rng = np.random.default_rng(0)
    n, N = 5, 203
    Ad = np.eye(n) + 0.05 * rng.standard_normal((n, n))
    Bd, bias, z0 = rng.standard_normal(n), rng.standard_normal(n), rng.standard_normal(n)
    u = rng.standard_normal(N)
    G, h = condensed_final_response(Ad, Bd, bias, z0, N, [1, 3])
    z = z0.copy()
    for uk in u:  # independent recursion
        z = Ad @ z + Bd * uk + bias
    np.testing.assert_allclose(G @ u + h, z[[1, 3]], rtol=1e-12)
    np.testing.assert_allclose(propagate(Ad, Bd, bias, z0, u)[:, -1], z, rtol=1e-12)


def test_implied_rows_drops_only_consistent_dependent_rows():
    G = np.array([[1.0, 0.0, 2.0], [0.0, 1.0, 1.0], [1.0, 1.0, 3.0], [1.0, 1.0, 3.0]])
    consistent = np.array([[1.0, 0.5], [2.0, 0.0], [3.0, 0.5], [3.5, 0.5]])
    drop = implied_rows(G, consistent, np.array([False, False, True, True]))
    # row 2 = row 0 + row 1 with its constants; row 3 has the same G but another constant
    np.testing.assert_array_equal(drop, [False, False, True, False])
    # a zero row with zero constants is implied
    zero = implied_rows(np.vstack([G[:1], 0 * G[:1]]), np.zeros((2, 2)),
                        np.array([False, True]))
    np.testing.assert_array_equal(zero, [False, True])


def test_condensed_lp_equals_banded_lp():
    banded, condensed = _desensitized_lp(False), _desensitized_lp(True)
    assert condensed.condensed.size == 2 and banded.condensed.size == 0
    for tf in (0.40, 0.43, 0.45):
        a, b = banded.solve(tf, 120), condensed.solve(tf, 120)
        assert a.phi == pytest.approx(b.phi, abs=1e-7)
        np.testing.assert_allclose(a.states[:, -1], b.states[:, -1], atol=1e-7)


def test_reach_derivative_matches_finite_difference():
    lp = _desensitized_lp(True)
    tf, step = 0.44, 1e-5
    sol = lp.solve(tf, 150, derivative=True)
    fd = (lp.solve(tf + step, 150).phi - lp.solve(tf - step, 150).phi) / (2 * step)
    assert sol.dphi_dtf == pytest.approx(fd, rel=1e-3)


def test_search_bracket_is_certified():
    lp = _desensitized_lp(True)
    rtol = 1e-7
    search = minimum_time(lp, 400, 0.3, rtol=rtol)
    assert search.lower < search.tf and search.tf - search.lower <= rtol * search.tf
    # independently: the reach LP at the lower end falls short, the exact LP at the upper
    # end reaches the target, and the exact LP is infeasible at the lower end
    assert lp.solve(search.lower, 400).phi < 1
    assert lp.solve(search.tf, 400, exact=True).phi == 1
    with pytest.raises(cf.InfeasibleError):
        lp.solve(search.lower * (1 - 1e-5), 400, exact=True)


def test_kept_solver_gives_the_fresh_solution():
    lp = _desensitized_lp(True)
    cache = SolverCache()
    first = lp.build(0.43, 200)
    second = lp.build(0.44, 200)
    solve_lp(first, "clarabel", 1e-10, polish=False, cache=cache)
    kept = solve_lp(second, "clarabel", 1e-10, polish=False, cache=cache)
    fresh = solve_lp(second, "clarabel", 1e-10, polish=False)
    assert kept.objective == pytest.approx(fresh.objective, abs=1e-9)
    np.testing.assert_allclose(kept.x, fresh.x, atol=1e-6)


def test_highs_time_limit_is_a_solver_error():
    ex = cf.paper.two_mass_example()
    m = cf.Manoeuvre(ex.sys, cf.rigid_translation(ex.sys, 0.1), umax=500, friction=ex.friction)
    lp = RestToRestLP.for_manoeuvre(m, velocity_epsilon=1e-6, breakaway_margin=1e-6,
                                    solver="highs")
    with pytest.raises(cf.SolverError, match="Time limit"):
        lp.solve(0.5, 400, exact=True, time_limit=1e-7)
    assert lp.solve(0.5, 400, exact=True, time_limit=60).inputs.size == 400


def test_near_steps_are_discretised_exactly_from_the_last_one():
    # the semigroup shortcut against the zero-order hold written here (scipy's expm of the
    # augmented matrix), at a step 1e-7 from one discretised before and at a far one
    from scipy.linalg import expm

    lp = _desensitized_lp(True)
    A, B = lp.plant.A, lp.plant.B
    n = A.shape[0]
    for dt in (1e-3, 1e-3 * (1 + 1e-7), 1e-3 * (1 - 3e-7), 2e-3):
        Ad, Bd = lp.discretize(dt)
        M = np.zeros((n + 1, n + 1))
        M[:n, :n], M[:n, n] = A * dt, B * dt
        E = expm(M)
        np.testing.assert_allclose(Ad, E[:n, :n], rtol=0, atol=1e-13 * np.abs(E).max())
        np.testing.assert_allclose(Bd, E[:n, n], rtol=0, atol=1e-13 * np.abs(E[:n, n]).max())


@pytest.mark.parametrize("solver", ["auto", "highs"])  # condensed and banded rows, vertices
def test_keep_sliding_turns_breakaway_rows_into_a_speed_the_body_keeps(solver):
    # one body (unit mass, Coulomb 0.5, positive inputs) moved by 1 in 3 s on 30 samples:
    # its velocity at the samples, from the test's own recursion v_{k+1} = v_k + dt (u_k - fc)
    coulomb, N, tf = 0.5, 30, 3.0
    dt = tf / N
    lp = RestToRestLP(cf.plant.frictional_plant(cf.mass_spring_chain([1.0], [])), [0, 0],
                      [1, 0], 0.0, 2.0, coulomb=coulomb, static=0.6, time_scale=3.0,
                      velocity_epsilon=1e-6, breakaway_margin=1e-6, solver=solver)

    def velocity(sol):
        return np.r_[0.0, np.cumsum(dt * (sol.inputs - coulomb))]

    v = velocity(lp.solve(tf, N, exact=True))
    k, speed = N // 3, 0.5  # a cruise a little faster than the free vertex's, at t = 1 s
    assert v[k] < speed and v[k + 1] < speed  # so the rows have something to change
    lp.add_cuts(N, dt, breakaway=[k])
    assert lp.solve(tf, N, exact=True).inputs[k] >= 0.6  # u_k >= f_s: a push at k
    assert lp.keep_sliding(N, speed) == 1  # the next solve drops that row
    cuts = lp.cuts[N]
    assert cuts.breakaway == set() and cuts.sliding == {k}
    lp.add_cuts(N, dt, breakaway=[k + 1])  # later breakaway cuts become sliding rows too
    assert cuts.breakaway == set() and cuts.sliding == {k, k + 1}
    sol = lp.solve(tf, N, exact=True)
    v = velocity(sol)
    assert v[k] >= (lp.velocity_floor + speed) * (1 - 1e-9)
    assert v[k + 1] >= (lp.velocity_floor + speed) * (1 - 1e-9)
    # and it still arrives at rest at 1 (x_N from the same recursion)
    position = np.sum(dt * v[:-1] + 0.5 * dt ** 2 * (sol.inputs - coulomb))
    assert abs(position - 1.0) < 1e-9 and abs(v[-1]) < 1e-9
