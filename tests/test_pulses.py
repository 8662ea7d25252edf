import numpy as np
import pytest

import ctrlfric as cf


def test_rigid_body_pulse_hand_computed():
    # d = 1 mm, M = 180 kg, f_c = 111 N, f_p = 500 N:
    # t_p = sqrt(2 * 0.001 * 180 * 111 / (500 * 389)) = 0.014334...
    p = cf.rigid_body_pulse(0.001, 180, 111, 500)
    tp = np.sqrt(2 * 0.001 * 180 * 111 / (500 * 389))
    assert p.durations[0] == pytest.approx(tp, rel=1e-12)
    assert p.tf == pytest.approx(tp * 500 / 111, rel=1e-12)


def test_rigid_body_pulse_moves_a_rigid_body_by_d():
    # independent: the stick-slip simulator on a single 180 kg body
    p = cf.rigid_body_pulse(0.001, 180, 111, 500)
    sys = cf.mass_spring_chain([180.0], [])
    resp = cf.simulate_friction(sys, p.breakpoints, p.amplitudes, cf.Friction(137, 111))
    assert resp.final_state[0] == pytest.approx(0.001, rel=1e-9)
    assert resp.events[-1][1] == "stick"


def test_rigid_body_pulse_errors():
    with pytest.raises(cf.CtrlfricError, match="exceed the Coulomb"):
        cf.rigid_body_pulse(0.001, 180, 111, 100)
    with pytest.raises(cf.CtrlfricError, match="positive"):
        cf.rigid_body_pulse(0.001, -1, 111, 500)


def test_pulse_sequence_sampling_and_json():
    p = cf.PulseSequence([0, 0.5, 1.25, 2], [2.0, -1.0, 0.0])
    t, u = p.sample(4)
    np.testing.assert_allclose(u, [2.0, -1.0, -0.5, 0.0])   # interval averages
    assert cf.PulseSequence.from_json(p.to_json()) == p
    assert p.count("bang") == 2 and p.count("off") == 1
    q = cf.PulseSequence.from_samples(t, u, -2, 2)
    # integral is preserved by the grouping
    np.testing.assert_allclose(q.integral(2.0), p.integral(2.0))


def test_transition_sample_belongs_to_switch():
    t = np.linspace(0, 5, 6)
    p = cf.PulseSequence.from_samples(t, [1, 1, 0.2, -1, -1], -1, 1)
    assert p.count() == 2
    assert p.switch_times[0] == pytest.approx(2.6)
    assert p.integral(5.0) == pytest.approx(np.sum([1, 1, 0.2, -1, -1]))


def test_design_pulses_match_equivalent_input(paper_designs):
    res = paper_designs[(0.01, False)]
    _, u = res.pulses.sample(time=res.time)
    # grouping moves impulse only inside transition samples: integrals agree
    np.testing.assert_allclose(np.sum(u * res.dt), np.sum(res.inputs_equivalent * res.dt),
                               rtol=1e-9)
