"""The final conditions in the plant's modes (ctrlfric._lp.modal): conditioning against a
response written here, the same minimum time as the conditions one per state, and the
high-order chains they open to the condensed LP."""

import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from oracles import _zoh

import ctrlfric as cf
import ctrlfric._lp.sampled as sampled
from ctrlfric._lp.modal import modal_rows
from ctrlfric._lp.sampled import RestToRestLP


def _issue_chain(n, seed):
    """A chain of the kind of issue 25 (0.5-2 kg, 2e3-2e4 N/m) and its total mass."""
    rng = np.random.default_rng(seed)
    masses = rng.uniform(0.5, 2.0, n)
    return cf.mass_spring_chain(masses, rng.uniform(2e3, 2e4, n - 1)), float(masses.sum())


def _scaled(sys, length, umax, T):
    """The chain's A and B in the LP's scaling (positions by L, velocities by L / T),
    written here."""
    A, B = np.asarray(sys.A, float), np.asarray(sys.B, float)[:, 0]
    n = A.shape[0] // 2
    D = np.r_[np.full(n, length), np.full(n, length / T)]
    return A * D[None, :] / D[:, None], B * umax / D


def _final_response(A, B, tf, N):
    """Columns: the final state's response to each of ``N`` unit input samples."""
    Ad, Bd = _zoh(A, B, tf / N)
    G = np.empty((A.shape[0], N))
    v = Bd
    for j in range(N - 1, -1, -1):
        G[:, j] = v
        v = Ad @ v
    return G


@settings(settings.get_profile("ci"), max_examples=25)
@given(n=st.integers(2, 12), seed=st.integers(0, 2**31))
def test_modal_rows_condition_the_final_response(n, seed):
    # the final state against the inputs at four times the rigid-body time (near the
    # minimum time of such chains), in the rows the LP uses (the mix, or the states where
    # it is not used): 200 random chains measured at most 452 (up to 3e8 one per state),
    # and the mix at least 243 times better wherever the states exceed 1e4
    sys, mass = _issue_chain(n, seed)
    T = np.sqrt(4 * 0.01 * mass / 50.0)  # the rigid-body time of a 1 cm move at 50 N
    A, B = _scaled(sys, 0.01, 50.0, T)
    R = modal_rows(A, B, T)
    G = _final_response(A, B, 4 * T, 400)
    per_state = np.linalg.cond(G)
    used = per_state if R is None else np.linalg.cond(R @ G)
    assert used <= 2e3
    if per_state > 1e4:
        assert R is not None and used <= per_state / 100


def test_modal_rows_fail_the_conditioning_check_without_the_mix():
    # the check above is not vacuous: the identity in place of the mix fails it on a
    # 10-mass chain
    sys, _ = _issue_chain(10, 2)
    T = 0.2
    A, B = _scaled(sys, 0.01, 50.0, T)
    G = _final_response(A, B, 4 * T, 400)
    assert np.linalg.cond(G) > 2e3
    assert np.linalg.cond(modal_rows(A, B, T) @ G) <= 2e3


def test_modal_rows_span_repeated_modes():
    # a desensitized design's plant repeats each mode (the sensitivity states, Jordan
    # blocks): its clusters give a basis of the invariant subspace, and the mix is
    # invertible
    ex = cf.paper.two_mass_example()
    aug = cf.augment_sensitivity(ex.sys, "k").sys
    A, B = np.asarray(aug.A, float), np.asarray(aug.B, float)[:, 0]
    R = modal_rows(A, B, 1.0)
    assert R is not None and np.linalg.cond(R) < 1e8
    G = _final_response(A, B, 4.0, 200)
    assert np.linalg.matrix_rank(R @ G) == np.linalg.matrix_rank(G)


@pytest.mark.parametrize("n, seed, friction", [(4, 1, False), (5, 1, True), (6, 3, False),
                                               (6, 3, True)])
def test_modal_and_per_state_conditions_give_one_minimum_time(monkeypatch, n, seed, friction):
    # any invertible mix of the final conditions is the same LP at sigma = 0: chains whose
    # LP uses the mix have the same minimum time with the conditions one per state
    sys, _ = _issue_chain(n, seed)
    xf = cf.rigid_translation(sys, 0.01)
    kw = dict(umax=50.0, friction=cf.Friction(8.0, 6.0) if friction else None,
              num_samples=200)
    lp = RestToRestLP.for_manoeuvre(cf.Manoeuvre(sys, xf, umax=50.0), velocity_epsilon=1e-6,
                                    breakaway_margin=1e-6)
    assert lp.final_mix is not None  # (the comparison is not of one LP with itself)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        mixed = cf.design_rest_to_rest(sys, xf, **kw)
        monkeypatch.setattr(RestToRestLP, "final_mix", property(lambda self: None))
        plain = cf.design_rest_to_rest(sys, xf, **kw)
    assert mixed.success and mixed.num_samples == plain.num_samples
    assert mixed.tf == pytest.approx(plain.tf, rel=3e-7)


@pytest.mark.parametrize("n, seed", [(10, 2), (20, 2), (20, 3), (50, 1)])
def test_high_order_chain_is_designed_by_the_condensed_lp(n, seed):
    # 10 to 50 masses, frictionless: the condensed LP designs them (before the modal
    # conditions the 20-mass designs ran out of their 60 s in banded interior-point LPs;
    # the 50-mass one did before its modes that the input cannot move were left free);
    # the input, propagated here, reaches the target to 1e-6 of the move
    sys, _ = _issue_chain(n, seed)
    xf = cf.rigid_translation(sys, 0.01)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", cf.SamplingWarning)
        res = cf.design_rest_to_rest(sys, xf, umax=50, num_samples=400)
    assert res.success and res.solver == "highs-condensed" and res.tf_certified
    A, B = np.asarray(sys.A, float), np.asarray(sys.B, float)[:, 0]
    Ad, Bd = _zoh(A, B, res.tf / 400)
    x = np.zeros(2 * n)
    for u in res.inputs:
        x = Ad @ x + Bd * u
    assert np.max(np.abs(x[:n] - 0.01)) <= 1e-6 * 0.01
    assert np.max(np.abs(x[n:])) <= 1e-6 * 0.01 / res.tf * 10


def test_a_frictional_design_that_misses_its_verification_is_designed_again_finer():
    # a 6-mass chain of issue 25 at N = 400: the body creeps backwards between samples
    # in the stick-slip model (1.7e-9 L); at N = 800 it does not.  With a backward-travel
    # limit of 1e-9 L (the default is the position tolerance, 1e-6 L) and without the
    # doublings the design is returned unverified; with them it is designed again at 2N
    sys, _ = _issue_chain(6, 1)
    xf = cf.rigid_translation(sys, 0.01)
    kw = dict(umax=50.0, friction=cf.Friction(8.0, 6.0), num_samples=400)
    strict = {"verify.backward_rtol": 1e-9}
    with cf.config.use(**{"design.resample": 0}, **strict):
        with pytest.warns(cf.VerificationWarning, match="backward travel"):
            coarse = cf.design_rest_to_rest(sys, xf, **kw)
    assert not coarse.success and coarse.resampled_from == ()
    with cf.config.use(**strict):
        res = cf.design_rest_to_rest(sys, xf, **kw)
    assert res.success and res.num_samples == 800 and res.resampled_from == (400,)
    assert "N = 400 missed" in res.message
    # the search on 800 samples started at the 400-sample design's t_f (no coarse grids)
    # and found the minimum of a design made on 800 samples directly
    assert res.search.history[0][:2] == (800, coarse.tf)
    with cf.config.use(**{"design.resample": 0}, **strict):
        direct = cf.design_rest_to_rest(sys, xf, **dict(kw, num_samples=800))
    assert abs(res.tf - direct.tf) <= 2e-7 * direct.tf
    # the returned input, propagated here with the Coulomb bias (the body slides), ends
    # on the target
    A, B = np.asarray(sys.A, float), np.asarray(sys.B, float)[:, 0]
    Ad, Bd = _zoh(A, B, res.tf / res.num_samples)
    x = np.zeros(12)
    for u in res.inputs:
        x = Ad @ x + Bd * (u - 6.0)
    assert np.max(np.abs(x[:6] - 0.01)) <= 1e-6 * 0.01


@pytest.mark.parametrize("bad", [-1, 1.5, True, "2"])
def test_a_bad_resample_setting_is_refused_with_its_name(bad):
    sys, _ = _issue_chain(2, 1)
    with cf.config.use(**{"design.resample": bad}):
        with pytest.raises(cf.CtrlfricError, match="design.resample"):
            cf.design_rest_to_rest(sys, cf.rigid_translation(sys, 0.01), umax=50.0,
                                   num_samples=60)


def test_modes_left_free_cannot_move_the_final_state_beyond_their_share():
    # a 50-mass chain near its minimum time: some modes are left free, and the input
    # within the bounds that moves each of them most (the signs of its response, from a
    # propagation written here) leaves a final-state error from them all of at most the
    # share (1e-8 of the scaled states)
    sys, _ = _issue_chain(50, 1)
    xf = cf.rigid_translation(sys, 0.01)
    lp = RestToRestLP.for_manoeuvre(cf.Manoeuvre(sys, xf, umax=50.0), velocity_epsilon=1e-6,
                                    breakaway_margin=1e-6)
    T, N, tf = lp.time_scale, 400, 1.3
    A, B = _scaled(sys, 0.01, 50.0, T)
    assert np.allclose(lp.state_scale, np.r_[np.full(50, 0.01), np.full(50, 0.01 / T)])
    free = lp.negligible_final_rows(tf, N)
    assert 4 <= free.sum() < 20
    W = lp.final_mix
    Winv = np.linalg.inv(W)
    G = W @ _final_response(A, B, tf, N)  # each mode's response to each input sample
    error = 0.0
    for i in np.flatnonzero(free):
        worst = np.sign(G[i])  # |w| <= 1
        error += np.abs(Winv[:, i]).max() * abs(G[i] @ worst)
    assert error <= sampled.NEGLIGIBLE_SHARE * min(1.0, T / tf)
    # the modes that matter are not free: the rigid body's and the strongest oscillation's
    strength = np.abs(G).sum(axis=1) * np.abs(Winv).max(axis=0)
    assert not free[np.argsort(strength)[-5:]].any()


def test_a_share_that_frees_the_conditions_that_matter_is_caught_by_the_verification(
        monkeypatch):
    # the share is what keeps the design right: one of 1e-3 (a thousand times the
    # verification's final-state tolerance) frees modes whose vibration is left at t_f,
    # and the verification's own propagation refuses the design
    sys, _ = _issue_chain(10, 2)
    xf = cf.rigid_translation(sys, 0.01)
    monkeypatch.setattr(sampled, "NEGLIGIBLE_SHARE", 1e-3)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = cf.design_rest_to_rest(sys, xf, umax=50.0, num_samples=200)
    assert not res.success
    assert any("linear final-state error" in f for f in res.verification.failures)


@pytest.mark.parametrize("solver", ["highs", "clarabel"])
def test_the_banded_lp_holds_no_rows_for_the_modes_left_free(monkeypatch, solver):
    # a free final condition has an infinite tolerance box; the banded LP wrote it as the
    # right-hand side of |e| <= sigma + box, which HiGHS refuses ("b_ub must not contain
    # inf") and which cost Clarabel its convergence (NumericalError at every t_f of a
    # 50-mass frictional chain).  A larger share frees two modes of a 20-mass chain here
    monkeypatch.setattr(sampled, "NEGLIGIBLE_SHARE", 1e-4)
    sys, _ = _issue_chain(20, 1)
    xf = cf.rigid_translation(sys, 0.01)
    lp = RestToRestLP.for_manoeuvre(cf.Manoeuvre(sys, xf, umax=50.0), velocity_epsilon=1e-6,
                                    breakaway_margin=1e-6, solver=solver)
    tf, N = 0.55, 100  # above the minimum time (0.479 s at N = 400)
    free = lp.negligible_final_rows(tf, N)
    assert free.any()
    program = lp.build(tf, N, exact=True)
    assert np.isfinite(program.b_ub).all()
    assert program.A_ub.shape[0] == 2 * int((~free).sum())  # no cuts: the held conditions
    sol = lp.solve(tf, N, exact=True)
    assert sol.backend == solver
    # the test's own propagation: the free modes move the final state by at most their
    # share; the rest is the banded form's accuracy (the verification judges each design's
    # own at 1e-6)
    A, B = _scaled(sys, 0.01, 50.0, lp.time_scale)
    Ad, Bd = _zoh(A, B, tf / N)
    z = np.zeros(40)
    for w in sol.inputs / 50.0:
        z = Ad @ z + Bd * w
    assert np.max(np.abs(z - xf / lp.state_scale)) <= sampled.NEGLIGIBLE_SHARE + 1e-5
    reach = lp.solve(tf, N, derivative=True)  # its derivative moves the rows it built
    assert reach.phi > 1 and reach.dphi_dtf > 0
