"""Rest-to-rest LP designs against the paper's cases and published benchmarks."""

import numpy as np
import pytest

import ctrlfric as cf


def _check_design(res, ex, d, positive):
    fr = ex.friction
    assert res.success
    lo = 0.0 if positive else -ex.umax
    tol = 1e-6 * ex.umax
    assert res.inputs.max() <= ex.umax + tol and res.inputs.min() >= lo - tol
    assert res.inputs_equivalent.max() <= ex.umax + tol
    assert res.inputs_equivalent.min() >= lo - tol
    assert res.inputs[0] >= fr.static                       # Eq. (11)
    assert res.frictional_velocity[1:-1].min() >= 0         # Eq. (10)
    assert res.verification.nonlinear_backward_travel < 1e-4
    # independent: integrate the equivalent input with solve_ivp through the stick-slip model
    sim = cf.simulate_friction(res.sys, res.time, res.inputs_equivalent, fr, method="ivp")
    target = cf.rigid_translation(res.sys, d)
    assert np.max(np.abs(sim.final_state[:2] - target[:2])) < 5e-3 * d
    energy = cf.residual_energy(ex.chain, sim.final_state, target)
    # near zero against the manoeuvre's kinetic energy scale 1/2 M (d / tf)^2
    assert energy < 1e-3 * 0.5 * 180 * (d / res.tf) ** 2


@pytest.mark.parametrize("d, positive", [(0.1, False), (0.001, False), (0.01, False),
                                         (0.001, True), (0.01, True)])
def test_paper_two_mass_designs_verified(paper_designs, two_mass, d, positive):
    _check_design(paper_designs[(d, positive)], two_mass, d, positive)


def test_three_switch_bang_bang_at_01(paper_designs):
    res = paper_designs[(0.1, False)]
    assert len(res.switch_times) == 3
    assert [k for _, _, k, _ in res.pulses.segments()] == ["bang"] * 4
    amps = [p["amplitude"] for p in res.pulses.pulses()]
    np.testing.assert_allclose(amps, [500, -500, 500, -500], rtol=1e-4)
    assert not res.stuck.any()


def test_bang_off_bang_equivalent_at_0001(paper_designs):
    res = paper_designs[(0.001, False)]
    segments = res.pulses.segments()
    kinds = [k for _, _, k, _ in segments]
    off = kinds.index("off")
    assert set(kinds[:off]) == {"bang"} and set(kinds[off + 1:]) <= {"bang", "compensation"}
    # bang-off-bang (Figure 5), except a short hold just before the body breaks away:
    # there the spring force is within 0.1 % of f_s and switching off would let it move
    comp = [(s, e) for s, e, k, _ in segments if k == "compensation"]
    assert len(comp) <= 1 and all(e - s <= 3 * res.dt for s, e in comp)
    assert kinds[-2:] == ["bang", "bang"]
    assert res.stuck.sum() > 0.3 * res.num_samples  # long stiction, Figure 4
    # raw LP input compensates friction and spring while stuck (Eq. 15); the equivalent
    # input is zero wherever the spring force (from the LP states) stays inside the band
    spring = 111111.1111 * (res.states[1] - res.states[0])
    inside = np.maximum(np.abs(spring[:-1]), np.abs(spring[1:])) <= (1 - 1e-3) * 137
    assert np.all(res.inputs_equivalent[res.stuck & inside] == 0)
    assert np.all(np.abs(res.inputs[res.stuck] - 111) < 137 + 1e-6)


def test_two_positive_pulses_of_different_widths_at_0001(paper_designs):
    res = paper_designs[(0.001, True)]
    pulses = res.pulses.pulses()
    assert len(pulses) == 2
    widths = [p["end"] - p["start"] for p in pulses]
    assert abs(widths[0] - widths[1]) > 0.1 * max(widths)
    assert all(p["amplitude"] == pytest.approx(500, rel=1e-4) for p in pulses)


def test_compensation_while_stuck_at_001(paper_designs):
    # Figures 6-7: the force needed to stay stuck is f_c - k (x2 - x1) in the LP
    res = paper_designs[(0.01, False)]
    k = 111111.1111
    x1, x2 = res.states[0, :-1], res.states[1, :-1]
    stuck = res.stuck
    np.testing.assert_allclose(res.inputs[stuck], 111 - k * (x2 - x1)[stuck], atol=5.0)
    assert any(k == "compensation" for _, _, k, _ in res.pulses.segments())


def test_floating_oscillator_benchmark():
    ex = cf.paper.floating_oscillator()
    res = cf.design_rest_to_rest(ex.sys, [1, 1, 0, 0], umax=1, num_samples=800)
    assert res.success
    # published time-optimal t_f = 4.2179 s, switches 1.00268, 2.10893, 3.21519
    assert res.tf == pytest.approx(4.21787, abs=2e-3)
    assert res.tf >= 4.21787 - 1e-5  # a sampled input cannot beat the continuous optimum
    np.testing.assert_allclose(res.switch_times, [1.00268, 2.10893, 3.21519], atol=3e-3)


def test_tf_converges_with_samples(two_mass):
    sys = two_mass.sys
    tfs = [cf.design_rest_to_rest(sys, cf.rigid_translation(sys, 0.1), umax=500,
                                  friction=two_mass.friction, num_samples=N).tf
           for N in (50, 100, 200, 400)]
    gaps = np.abs(np.diff(tfs))
    assert np.all(np.diff(tfs) <= 1e-9)   # finer grids never need more time here
    assert gaps[-1] < gaps[0] / 3


def test_solvers_agree(two_mass):
    sys = two_mass.sys
    kw = dict(umax=500, friction=two_mass.friction, num_samples=60)
    a = cf.design_rest_to_rest(sys, cf.rigid_translation(sys, 0.01), solver="clarabel", **kw)
    b = cf.design_rest_to_rest(sys, cf.rigid_translation(sys, 0.01), solver="highs", **kw)
    assert a.success and b.success
    assert a.tf == pytest.approx(b.tf, rel=1e-6)


def test_scaling_1mm_as_accurate_as_1m(two_mass):
    # positions and forces scale together: a 1 m move with 1000x forces is the
    # 1 mm move in other units, so t_f and the relative errors must agree
    sys = two_mass.sys
    small = cf.design_rest_to_rest(sys, cf.rigid_translation(sys, 0.001), umax=500,
                                   friction=cf.Friction(137, 111), num_samples=200)
    big = cf.design_rest_to_rest(sys, cf.rigid_translation(sys, 1.0), umax=500e3,
                                 friction=cf.Friction(137e3, 111e3), num_samples=200)
    assert small.tf == pytest.approx(big.tf, rel=1e-6)
    assert small.final_state_error < 1e-6 and big.final_state_error < 1e-6
    np.testing.assert_allclose(small.inputs * 1000, big.inputs, atol=1e-3 * 500e3)


def test_negative_move_mirrors_positive(two_mass):
    sys = two_mass.sys
    kw = dict(umax=500, friction=two_mass.friction, num_samples=200)
    fwd = cf.design_rest_to_rest(sys, cf.rigid_translation(sys, 0.01), **kw)
    back = cf.design_rest_to_rest(sys, cf.rigid_translation(sys, -0.01), **kw)
    assert back.success
    assert back.tf == pytest.approx(fwd.tf, rel=1e-7)
    np.testing.assert_allclose(back.inputs_equivalent, -fwd.inputs_equivalent, atol=1e-3)


def test_three_mass_design_reaches_target(three_mass):
    sys = three_mass.sys
    for d in (0.001, 0.1):
        res = cf.design_rest_to_rest(sys, cf.rigid_translation(sys, d), umax=500,
                                     friction=three_mass.friction, num_samples=300)
        assert res.success
        sim = cf.simulate_friction(sys, res.time, res.inputs_equivalent, three_mass.friction,
                                   method="ivp")
        assert np.max(np.abs(sim.final_state[:3] - d)) < 5e-3 * d


def test_generic_statespace_with_mass_not_first():
    # friction on the middle mass of a three-mass chain, given as a plain ct.ss
    import control as ct

    chain = cf.MassSpringChain([1.0, 2.0, 1.0], [50.0, 50.0], actuated=1)
    A, B = chain.matrices()
    sys = ct.ss(A, B, np.eye(6), 0)
    res = cf.design_rest_to_rest(sys, [0.2, 0.2, 0.2, 0, 0, 0], umax=20,
                                 friction=cf.Friction(3, 2), num_samples=200)
    assert res.success and res.frictional_velocity[1:-1].min() >= 0
    assert res.inputs[0] >= 3


def test_result_response_and_plot(paper_designs):
    import control as ct
    import matplotlib.figure

    res = paper_designs[(0.01, True)]
    resp = res.response()
    assert isinstance(resp, ct.TimeResponseData)
    t, y = resp
    assert y.shape == (2, res.num_samples + 1)
    cplt = res.plot()
    assert isinstance(cplt, ct.ControlPlot) and isinstance(cplt.figure, matplotlib.figure.Figure)
    d = res.to_dict()
    assert len(d["u"]) == res.num_samples and d["tf"] == res.tf
