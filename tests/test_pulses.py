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


# ---- exact switch times ------------------------------------------------------------

def test_refined_floating_oscillator_matches_closed_form():
    sys = cf.mass_spring_chain([1, 1], 1.0)
    res = cf.design_rest_to_rest(sys, [1, 1, 0, 0], umax=1, num_samples=60)
    ref = cf.refine(res)
    assert ref.success and ref.method == "newton"
    # closed-form time-optimal benchmark: 1.00268, 2.10893, 3.21519, t_f 4.21787
    np.testing.assert_allclose(ref.switch_times, [1.0026784, 2.1089333, 3.2151881], atol=1e-6)
    assert ref.tf == pytest.approx(4.2178665, abs=1e-6)
    assert ref.tf <= res.tf
    # independent: simulate the refined bang-bang input (no friction) to rest at the target
    sim = cf.simulate_friction(sys, ref.pulses.breakpoints, ref.pulses.amplitudes)
    np.testing.assert_allclose(sim.final_state, [1, 1, 0, 0], atol=1e-10)


def test_refined_switch_times_do_not_depend_on_N():
    sys = cf.mass_spring_chain([1, 1], 1.0)
    a = cf.refine(cf.design_rest_to_rest(sys, [1, 1, 0, 0], umax=1, num_samples=40))
    b = cf.refine(cf.design_rest_to_rest(sys, [1, 1, 0, 0], umax=1, num_samples=400))
    np.testing.assert_allclose(a.switch_times, b.switch_times, atol=1e-10)


@pytest.mark.parametrize("d, positive", [(0.1, False), (0.001, False), (0.01, False),
                                         (0.001, True), (0.01, True)])
def test_refined_paper_designs(paper_designs, two_mass, d, positive):
    res = paper_designs[(d, positive)]
    ref = cf.refine(res)
    assert ref.success
    assert ref.tf <= res.tf + 1e-12
    # independent: the refined input through the solve_ivp stick-slip integrator
    sim = cf.simulate_friction(res.sys, ref.pulses.breakpoints, ref.pulses.amplitudes,
                               two_mass.friction, method="ivp")
    target = cf.rigid_translation(res.sys, d)
    assert np.max(np.abs(sim.final_state[:2] - d)) < 1e-6 * d
    e_ref = cf.residual_energy(two_mass.chain, sim.final_state, target)
    # at rest: the residual energy is below 1e-12 of the move's kinetic energy scale
    scale = 0.5 * two_mass.chain.masses.sum() * (d / ref.tf) ** 2
    assert e_ref < 1e-12 * scale


def test_refined_positive_pulse_keeps_two_pulses(paper_designs):
    ref = cf.refine(paper_designs[(0.001, True)])
    assert ref.method == "shooting" and len(ref.pulses.pulses()) == 2
    assert ref.backward_travel < 1e-6
    assert [k for _, k in ref.response.events][:2] == ["stick", "breakaway"]


def test_refined_desensitized_keeps_sensitivities_zero():
    sys = cf.mass_spring_chain([1, 1], 1.0)
    res = cf.design_rest_to_rest(sys, [1, 1, 0, 0], umax=1, desensitize="k", num_samples=100)
    ref = cf.refine(res)
    assert ref.success and ref.tf <= res.tf and ref.tf == pytest.approx(5.8660, abs=1e-3)
    aug = cf.augment_sensitivity(sys, "k")
    fin = cf.simulate_friction(aug.sys, ref.pulses.breakpoints, ref.pulses.amplitudes).final_state
    np.testing.assert_allclose(fin, [1, 1, 0, 0, 0, 0], atol=1e-9)


def test_refine_errors(two_mass):
    sys = two_mass.sys
    res = cf.design_rest_to_rest(sys, cf.rigid_translation(sys, 0.1), umax=500,
                                 friction=two_mass.friction, num_samples=60,
                                 robust=cf.RangeRobustness("k", (0.9, 1.1), 0.05))
    with pytest.raises(cf.CtrlfricError, match="range-robust"):
        cf.refine(res)
    ok = cf.design_rest_to_rest(sys, cf.rigid_translation(sys, 0.1), umax=500,
                                friction=two_mass.friction, num_samples=60)
    with pytest.raises(cf.CtrlfricError, match="method"):
        cf.refine(ok, method="magic")


# ---- switching map and comparison --------------------------------------------------

def test_switching_map_regions_in_order(two_mass):
    m = cf.switching_map(two_mass.sys, two_mass.friction, two_mass.umax,
                         [1e-4, 1e-3, 7e-3, 0.05, 0.1], num_samples=120, progress=False)
    assert m.verified.all() and m.success
    assert m.regions == ["I", "I", "II", "III", "III"]
    # Region I and III designs are two positive pulses: three interior switches
    assert all(len(s) == 3 for s, r in zip(m.switch_times, m.regions, strict=True)
               if r != "II")
    assert np.all(np.diff(m.tf) > 0)  # t_f grows with the displacement (Figure 10)
    assert "Region" not in m.table()
    lines = m.plot().lines[0, 0]  # t1, t2, ... (NaN where fewer), then t_f
    assert len(lines) == max(len(s) for s in m.switch_times) + 1
    np.testing.assert_array_equal(lines[-1].get_ydata(), m.tf)
    np.testing.assert_array_equal(lines[0].get_ydata(), [s[0] for s in m.switch_times])


def test_switching_map_with_executor(two_mass):
    from concurrent.futures import ThreadPoolExecutor

    d = [1e-3, 0.05]
    serial = cf.switching_map(two_mass.sys, two_mass.friction, 500, d, num_samples=80,
                              progress=False)
    with ThreadPoolExecutor(2) as pool:
        pooled = cf.switching_map(two_mass.sys, two_mass.friction, 500, d, num_samples=80,
                                  executor=pool, progress=False)
    np.testing.assert_allclose(serial.tf, pooled.tf, rtol=1e-12)
    assert serial.regions == pooled.regions


def test_progress_bar_only_when_slow_and_asked(capsys, monkeypatch):
    from ctrlfric.io import progress
    from ctrlfric.studies import parallel

    parallel.map_sweep(abs, [1, 2], progress=True)
    assert capsys.readouterr().err == ""          # quicker than PROGRESS_DELAY
    monkeypatch.setattr(progress, "PROGRESS_DELAY", 0.0)
    parallel.map_sweep(abs, [1, 2], progress=True, label="demo")
    err = capsys.readouterr().err
    assert "demo" in err and "2/2" in err
    parallel.map_sweep(abs, [1, 2], label="auto")  # stderr is not a terminal here
    parallel.map_sweep(abs, [1, 2], progress=False, label="off")
    assert capsys.readouterr().err == ""
    monkeypatch.setattr(progress, "_in_notebook", lambda: True)
    monkeypatch.delenv("TQDM_DISABLE", raising=False)
    assert progress.progress_enabled(None)
    monkeypatch.setenv("TQDM_DISABLE", "1")
    assert not progress.progress_enabled(None)
    with pytest.raises(cf.CtrlfricError, match="progress must be"):
        progress.progress_enabled("yes")


def test_compare_pulse_designs_figure16():
    cmp = cf.compare_pulse_designs(num_samples=200)
    E = cmp.residual_energy
    # nominal plant: the rigid-body pulse leaves by far the most vibration
    assert E[0, 0] > 100 * E[1, 0] and E[0, 0] > 100 * E[2, 0]
    # +20 % stiffness: the desensitized three-pulse input performs best
    assert E[2, 1] < E[1, 1] < E[0, 1]
    assert len(cmp.designs[1].pulses.pulses()) == 3 and len(cmp.designs[0].pulses.pulses()) == 2
    assert "rigid-body" in cmp.table()
    cplt = cmp.plot()
    assert cplt.axes.shape == (3, 3)
    for i in range(3):
        u = cplt.lines[i, 0][0]  # the input, held from each breakpoint
        np.testing.assert_array_equal(u.get_xdata(), cmp.inputs[i].breakpoints)
        for j in range(2):
            x1 = cplt.lines[i, 1 + j][0]
            np.testing.assert_array_equal(x1.get_ydata(), cmp.responses[i][j].states[0])


def test_switching_map_bad_distances(two_mass):
    with pytest.raises(cf.CtrlfricError, match="positive"):
        cf.switching_map(two_mass.sys, two_mass.friction, 500, [0.01, -1], progress=False)
