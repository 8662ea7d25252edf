"""Desensitized designs (Section 5) against published benchmarks and the paper."""

import numpy as np
import pytest

import ctrlfric as cf


def test_eq24_reproduced():
    m1, m2, k = 80.0, 100.0, 111111.1111
    aug = cf.augment_sensitivity(cf.MassSpringChain([m1, m2], k), "k",
                                 eliminate_rigid_body=True)
    A = aug.sys.A
    # Eq. (24): M_aug^-1 K_aug with s2 normalised by k (s~ = k s2): the s-row is
    # [-1/m2, 1/m2, k/m1 + k/m2] times k for the x columns
    stiff = -A[np.ix_([2, 3, 5], [0, 1, 4])]
    expected = np.array([[k / m1, -k / m1, 0], [-k / m2, k / m2, 0],
                         [-k / m2, k / m2, k / m1 + k / m2]])
    np.testing.assert_allclose(stiff, expected, rtol=1e-7)


def test_eq25_reproduced():
    m, k = 100.0, 111111.1111
    aug = cf.augment_sensitivity(cf.MassSpringChain([m, m, m], k), "k",
                                 eliminate_rigid_body=True)
    A = aug.sys.A
    stiff = -A[np.ix_([3, 4, 5, 8, 9], [0, 1, 2, 6, 7])]
    m1 = m2 = m3 = m
    expected = np.array([
        [k / m1, -k / m1, 0, 0, 0],
        [-k / m2, 2 * k / m2, -k / m2, 0, 0],
        [0, -k / m3, k / m3, 0, 0],
        [-k / m2, 2 * k / m2, -k / m2, (k * m2 + 2 * k * m1) / (m1 * m2),
         (k * m3 - k * m1) / (m1 * m2)],
        [0, -k / m3, k / m3, -k / m3, k / m3]])
    np.testing.assert_allclose(stiff, expected, rtol=1e-7, atol=1e-6)


def test_sensitivity_matches_finite_difference_of_simulation():
    # s = dx/dlog(k) from the augmented model vs two simulations with k scaled
    chain = cf.MassSpringChain([1.0, 2.0], 3.0, dampers=0.2)
    aug = cf.augment_sensitivity(chain, ["k", "m2"], eliminate_rigid_body=False)
    t = np.linspace(0, 3, 7)
    u = np.array([1, -1, 0.5, 0, 1, -0.5])
    sim = cf.simulate_friction(aug.sys, t, u)
    h = 1e-6
    for j, p in enumerate(["k", "m2"]):
        up = cf.simulate_friction(chain.scaled(p, np.exp(h)).statespace(), t, u).final_state
        dn = cf.simulate_friction(chain.scaled(p, np.exp(-h)).statespace(), t, u).final_state
        fd = (up - dn) / (2 * h)
        # states of a block are [c, s2 - c, c', s2' - c'] with c the mass-weighted mean
        m = chain.masses
        c, cv = m @ fd[:2] / m.sum(), m @ fd[2:] / m.sum()
        fd = np.r_[c, fd[1] - c, cv, fd[3] - cv]
        np.testing.assert_allclose(sim.final_state[4 + 4 * j:8 + 4 * j], fd, rtol=1e-5,
                                   atol=1e-8)


def test_desensitized_floating_oscillator_benchmark():
    sys = cf.mass_spring_chain([1, 1], 1.0)
    res = cf.design_rest_to_rest(sys, [1, 1, 0, 0], umax=1, desensitize="k", num_samples=600)
    assert res.success
    assert res.tf == pytest.approx(5.8660, abs=3e-3)   # published robust time-optimal
    assert len(res.switch_times) == 5
    np.testing.assert_allclose(res.sensitivity_states[:, -1], 0, atol=1e-6)


def test_elimination_does_not_change_tf():
    sys = cf.mass_spring_chain([1, 1], 1.0)
    a = cf.design_rest_to_rest(sys, [1, 1, 0, 0], umax=1, desensitize="k", num_samples=200,
                               eliminate_rigid_body=True)
    b = cf.design_rest_to_rest(sys, [1, 1, 0, 0], umax=1, desensitize="k", num_samples=200,
                               eliminate_rigid_body=False)
    assert a.tf == pytest.approx(b.tf, rel=1e-6)


@pytest.fixture(scope="module")
def regular_and_desensitized():
    ex = cf.paper.two_mass_example()
    out = {}
    for d in (0.001, 0.1):
        kw = dict(umax=500, friction=ex.friction)
        target = cf.rigid_translation(ex.sys, d)
        out[d] = (cf.design_rest_to_rest(ex.sys, target, **kw),
                  cf.design_rest_to_rest(ex.sys, target, desensitize="k", **kw))
    return out


def test_nine_switch_bang_bang_at_01(regular_and_desensitized):
    res = regular_and_desensitized[0.1][1]
    assert res.success and not res.stuck.any()
    assert len(res.switch_times) == 9
    assert all(k == "bang" for _, _, k, _ in res.pulses.segments())


@pytest.mark.parametrize("d", [0.001, 0.1])
def test_desensitized_leaves_less_energy_under_stiffness_error(regular_and_desensitized, d):
    regular, robust = regular_and_desensitized[d]
    assert not np.allclose(regular.inputs_equivalent[:50], robust.inputs_equivalent[:50])
    assert robust.tf > regular.tf
    _, e_reg = cf.residual_energy_sweep(regular, "k", [0.8, 1.2])
    _, e_rob = cf.residual_energy_sweep(robust, "k", [0.8, 1.2])
    assert np.all(e_rob < 0.5 * e_reg)


@pytest.mark.parametrize("d, pulses", [(0.001, 3), (0.1, 5)])
def test_positive_desensitized_pulse_counts(d, pulses):
    ex = cf.paper.two_mass_example()
    res = cf.design_rest_to_rest(ex.sys, cf.rigid_translation(ex.sys, d), umax=500,
                                 friction=ex.friction, positive=True, desensitize="k")
    assert res.success
    assert len(res.pulses.pulses()) == pulses  # Figure 13


@pytest.mark.parametrize("d, positive", [(0.001, True), (0.01, True), (0.1, False)])
def test_three_mass_desensitized_reach_target(d, positive):
    ex = cf.paper.three_mass_example()
    res = cf.design_rest_to_rest(ex.sys, cf.rigid_translation(ex.sys, d), umax=500,
                                 friction=ex.friction, positive=positive, desensitize="k",
                                 num_samples=400)
    assert res.success
    sim = cf.simulate_friction(ex.sys, res.time, res.inputs_equivalent, ex.friction,
                               method="ivp")
    assert np.max(np.abs(sim.final_state[:3] - d)) < 1e-2 * d


def test_several_parameters_and_second_order():
    sys = cf.mass_spring_chain([1, 1, 1], [1.0, 1.5])
    one = cf.design_rest_to_rest(sys, [1, 1, 1, 0, 0, 0], umax=1, desensitize="k1",
                                 num_samples=200)
    two = cf.design_rest_to_rest(sys, [1, 1, 1, 0, 0, 0], umax=1, desensitize="k1,k2",
                                 num_samples=200)
    mass = cf.design_rest_to_rest(sys, [1, 1, 1, 0, 0, 0], umax=1, desensitize=["k1", "m2"],
                                  num_samples=200)
    second = cf.design_rest_to_rest(sys, [1, 1, 1, 0, 0, 0], umax=1, desensitize="k1",
                                    sensitivity_order=2, num_samples=200)
    assert all(r.success for r in (one, two, mass, second))
    # more conditions never allow a shorter manoeuvre (up to the search's tf_rtol = 1e-7)
    rtol = cf.config.defaults["design.tf_rtol"]
    assert two.tf >= one.tf * (1 - 2 * rtol) and mass.tf >= one.tf * (1 - 2 * rtol)
    assert second.tf > one.tf
    # independent check: the augmented model run on each input ends with zero
    # deformation sensitivities for the parameters it was designed against
    aug = cf.augment_sensitivity(sys, ["k1", "k2", "m2"], eliminate_rigid_body=False)
    for res, blocks in ((two, [0, 1]), (mass, [0, 2])):
        final = cf.simulate_friction(aug.sys, res.time, res.inputs).final_state
        for b in blocks:
            blk = final[6 + 6 * b: 12 + 6 * b]
            np.testing.assert_allclose(np.delete(blk, 0), 0, atol=1e-5)
    # the second-order design is flatter at +-20 % error in k1
    _, e1 = cf.residual_energy_sweep(one, "k1", [0.8, 1.2])
    _, e2 = cf.residual_energy_sweep(second, "k1", [0.8, 1.2])
    assert np.all(e2 < e1)


def test_bad_sensitivity_requests():
    chain = cf.MassSpringChain([1, 1], 1.0)
    with pytest.raises(cf.ModelError, match="unknown parameter"):
        cf.augment_sensitivity(chain, "q")
    with pytest.raises(cf.ModelError, match="order"):
        cf.augment_sensitivity(chain, "k", order=3)
    with pytest.raises(cf.ModelError, match="mass parameter"):
        cf.augment_sensitivity(chain, "m1", eliminate_rigid_body=True)


def test_cli_desensitize_json(capsys):
    import json

    from ctrlfric.cli import main

    code = main(["design", "--masses", "1", "1", "--springs", "1", "--umax", "1",
                 "--distance", "1", "--samples", "200", "--desensitize", "k", "--json"])
    data = json.loads(capsys.readouterr().out)
    assert code == 0 and len(data["u"]) == 200 and len(data["u_equivalent"]) == 200
    assert data["tf"] == pytest.approx(5.866, abs=0.02)
