"""The stick-slip simulator against closed forms and an independent integrator."""

import control as ct
import numpy as np
import pytest

import ctrlfric as cf


def test_single_mass_closed_form():
    # u = 2 N for 1 s on 1 kg with f_c = 1: v(1) = 1, x(1) = 0.5;
    # then friction alone stops it at t = 2, x = 1, and it stays stuck.
    sys = cf.mass_spring_chain([1.0], [])
    resp = cf.simulate_friction(sys, [0, 1, 3], [2.0, 0.0], cf.Friction(1.5, 1.0))
    assert resp.events[0][1] == "stick"
    assert resp.events[0][0] == pytest.approx(2.0, abs=1e-12)
    np.testing.assert_allclose(resp.final_state, [1.0, 0.0], atol=1e-12)


def test_below_breakaway_stays_stuck():
    sys = cf.mass_spring_chain([1.0], [])
    resp = cf.simulate_friction(sys, [0, 1], [1.4], cf.Friction(1.5, 1.0))
    np.testing.assert_array_equal(resp.final_state, [0.0, 0.0])
    assert np.all(resp.mode == cf.simulation.simulate.STUCK)


def test_breakaway_when_force_exceeds_static():
    sys = cf.mass_spring_chain([2.0], [])
    resp = cf.simulate_friction(sys, [0, 1], [1.6], cf.Friction(1.5, 1.0))
    # slides with (1.6 - 1.0) / 2 = 0.3 m/s^2
    np.testing.assert_allclose(resp.final_state, [0.15, 0.3], rtol=1e-12)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_exact_matches_solve_ivp(seed):
    rng = np.random.default_rng(seed)
    sys = cf.mass_spring_chain([1.0, 3.0, 2.0], [10.0, 4.0], dampers=0.1)
    t = np.linspace(0, 6, 13)
    u = rng.uniform(-4, 4, 12)
    fr = cf.Friction(1.3, 1.0)
    exact = cf.simulate_friction(sys, t, u, fr, method="exact")
    ivp = cf.simulate_friction(sys, t, u, fr, method="ivp")
    assert [k for _, k in exact.events] == [k for _, k in ivp.events]
    np.testing.assert_allclose([e for e, _ in exact.events], [e for e, _ in ivp.events],
                               atol=1e-8)
    np.testing.assert_allclose(exact.final_state, ivp.final_state, atol=1e-8)
    assert len(exact.events) > 0


def test_reversal_happens():
    sys = cf.mass_spring_chain([1.0, 3.0], [10.0])
    resp = cf.simulate_friction(sys, np.linspace(0, 5, 11), np.r_[3.0, 3.0, np.zeros(8)],
                                cf.Friction(1.3, 1.0))
    assert "reversal" in [k for _, k in resp.events]


def test_frictionless_matches_forced_response():
    import control as ct

    sys = cf.mass_spring_chain([1.0, 1.0], 1.0)
    t = np.linspace(0, 4, 9)
    u = np.array([1, 1, -1, -1, 1, 1, -1, -1.0])
    resp = cf.simulate_friction(sys, t, u)
    ref = ct.forced_response(ct.sample_system(sys, 0.5), t, np.r_[u, 0])
    np.testing.assert_allclose(resp.final_state, ref.states[:, -1], atol=1e-12)
    # without friction there is one linear mode: the driven body turns (its velocity
    # changes sign) without an event, and the zero friction of Friction.none() is the same
    v = resp.states[2]
    assert np.any(v[:-1] * v[1:] < 0) and resp.events == []
    zero = cf.simulate_friction(sys, t, u, cf.Friction.none())
    np.testing.assert_allclose(zero.final_state, resp.final_state, atol=1e-14)


def test_response_is_time_response_data():
    import control as ct

    sys = cf.mass_spring_chain([1.0, 1.0], 1.0)
    resp = cf.simulate_friction(sys, [0, 1, 2], [1.0, -1.0], cf.Friction(0.2, 0.1))
    assert isinstance(resp, ct.TimeResponseData)
    assert resp.states.shape[0] == 4 and resp.mode.shape == resp.time.shape


@pytest.mark.parametrize("time, inputs, match", [
    ([0, 1], [1, 2, 3], "inputs must have"),
    ([1, 0], [1], "increasing"),
    ([0, 1], [np.nan], "NaN"),
])
def test_bad_simulation_input(time, inputs, match):
    sys = cf.mass_spring_chain([1.0], [])
    with pytest.raises(cf.CtrlfricError, match=match):
        cf.simulate_friction(sys, time, inputs)


def test_residual_energy_closed_form():
    chain = cf.MassSpringChain([1.0, 2.0], 4.0)
    assert cf.residual_energy(chain, [0.1, 0, 0, 1], [0, 0, 0, 0]) == pytest.approx(1.02)
    # rigid translation stores nothing in the spring
    assert cf.residual_energy(chain, [0.3, 0.3, 0, 0], [0, 0, 0, 0]) == pytest.approx(0.0)


def test_touching_stick_between_substeps_is_found():
    # issue 9: a velocity that reaches zero and recovers within one event sub-step.
    # The input is the equivalent input of an earlier (faulty) design of this plant,
    # stored in tests/data; solve_ivp (DOP853 with events) is the reference.
    data = np.load(__file__.replace("test_simulate.py", "data/missed_stick.npz"))
    sys = cf.mass_spring_chain([0.148472, 1.884972], 151200.902)
    fr = cf.Friction(2.697512, 1.521909)
    exact = cf.simulate_friction(sys, data["time"], data["u"], fr)
    ivp = cf.simulate_friction(sys, data["time"], data["u"], fr, method="ivp")
    assert [k for _, k in ivp.events][:2] == ["stick", "breakaway"]
    assert [k for _, k in exact.events] == [k for _, k in ivp.events]
    np.testing.assert_allclose([t for t, _ in exact.events], [t for t, _ in ivp.events],
                               atol=1e-9)
    np.testing.assert_allclose(exact.final_state, ivp.final_state, rtol=0, atol=1e-9)
    # the body does not reach its target: the stick costs 4e-5 m of a 5.2 mm move
    assert abs(exact.final_state[0] - 5.213512991973134e-3) > 1e-5


def test_initial_state_under_both_names_is_a_type_error():
    sys = cf.mass_spring_chain([1.0], [])
    t = np.array([0.0, 1.0])
    a = cf.simulate_friction(sys, t, [1.0], x0=[0.0, 1.0])
    b = cf.simulate_friction(sys, t, [1.0], initial_state=[0.0, 1.0])
    np.testing.assert_array_equal(a.final_state, b.final_state)
    with pytest.raises(TypeError, match="not both"):
        cf.simulate_friction(sys, t, [1.0], None, [0.0, 1.0], x0=[0.0, 2.0])


def test_a_breakaway_that_the_force_barely_reaches_is_found_by_both_simulators():
    # a 6-mass positive desensitized design of the large property profile: held at
    # t = 0.150387 s, the force on the body rises to f_s (exceeding it by 3e-6 N) at
    # t = 0.155737 s.  solve_ivp's sign test missed this crossing inside one step and
    # called the design wrong; the stuck dynamics integrated here by the test's own
    # matrix exponential cross f_s there, and both simulators now break away there.
    from scipy.linalg import expm

    data = np.load(__file__.replace("test_simulate.py", "data/missed_breakaway.npz"))
    sys = cf.mass_spring_chain(
        [1.0000000000220182, 10.01106495492851, 0.48716322770205284, 1.0, 1.0, 1.0],
        [31622.776601683792, 31622.776601683792, 16523.607780688006, 128421.4829088213, 100.0],
        [6.258017335506627, 0.10000230261160267, 1.0, 0.07487761180648224,
         2.9429393442471774], actuated=1)
    fr = cf.Friction(0.14087674361119598, 0.11739728634266333)
    exact = cf.simulate_friction(sys, data["time"], data["u"], fr)
    ivp = cf.simulate_friction(sys, data["time"], data["u"], fr, method="ivp")
    assert [k for _, k in exact.events] == [k for _, k in ivp.events]
    np.testing.assert_allclose([t for t, _ in exact.events], [t for t, _ in ivp.events],
                               atol=1e-8)
    np.testing.assert_allclose(exact.final_state, ivp.final_state, rtol=0, atol=1e-9)
    # the test's own stuck dynamics from the stick before the disputed breakaway
    (t_stick, kind), (t_break, _) = exact.events[8], exact.events[9]
    assert kind == "stick" and 0.1503 < t_stick < 0.1505
    i = int(np.argmin(np.abs(exact.time - t_stick)))
    A = np.asarray(sys.A).copy()
    vel = 7  # v2, the pushed mass
    gain = float(np.asarray(sys.B)[vel, 0])
    force_row = A[vel] / gain
    A[vel] = 0.0
    step = expm(A * 1e-6)
    x, t = exact.states[:, i].copy(), exact.time[i]
    while abs(force_row @ x + data["u"][np.searchsorted(data["time"], t, "right") - 1]) \
            < fr.static and t < t_stick + 0.02:
        x, t = step @ x, t + 1e-6
    assert t == pytest.approx(t_break, abs=2e-6)


@pytest.mark.parametrize("t1", [0.3, 0.7, 1.0])
def test_arrival_at_rest_at_the_final_time_is_a_stick(t1):
    # push 2 N then -1 N on a 1 kg body with f_c = 0.5 N: +-1.5 m/s^2, at rest again at
    # 2 t1 exactly, 1.5 t1^2 further (closed form).  The input ends there, so the body
    # sticks; the -1 N still applied at that instant would have reversed it
    sys = cf.mass_spring_chain([1.0], [])
    res = cf.simulate_friction(sys, [0, t1, 2 * t1], [2.0, -1.0], cf.Friction(0.6, 0.5))
    assert res.events == [(pytest.approx(2 * t1, rel=1e-12), "stick")]
    np.testing.assert_allclose(res.final_state, [1.5 * t1 ** 2, 0.0], atol=1e-12)


def test_a_hold_of_many_fast_periods_is_refused_not_simulated_for_hours():
    # a 1.4e11 m move of a chain with a 208 Hz mode, 70 samples: the LP finds an input held
    # for 7.5e4 s a sample, whose stick-slip check would take 1.7e10 sub-steps (it ran for
    # minutes and took 16 GB before the limit); refused at once with what to change (the
    # LP's t_f on this grid moves with its rounding: 5.1e6 s once, 2.7e6 s now)
    sys = cf.mass_spring_chain([1.4038841592334752, 1.0], 1e6, dampers=7.950366605354028,
                               actuated=1)
    fr = cf.Friction(static=1.4538686755861963, coulomb=1.0)
    with pytest.warns(cf.SamplingWarning):
        with pytest.raises(cf.VerificationError, match=r"cannot be verified.*\de\+(09|10) sub-"
                                                   r".*num_samples >="):
            cf.design_rest_to_rest(sys, cf.rigid_translation(sys, 138988659317.05753),
                                   umax=1.7446424107034355, friction=fr, positive=True,
                                   num_samples=70)
    # the limit counts only holds longer than a grid that resolves the mode needs: the
    # paper's designs (8 sub-steps an interval at most) still run under a tiny limit
    ex = cf.paper.two_mass_example()
    res = cf.design_rest_to_rest(ex.sys, cf.rigid_translation(ex.sys, 0.01), umax=ex.umax,
                                 friction=ex.friction, num_samples=200)
    with cf.config.use(**{"simulate.max_substeps": 10}):
        cf.simulate_friction(ex.sys, res.time, res.inputs_equivalent, ex.friction)
        with pytest.raises(cf.CtrlfricError, match="simulate.max_substeps"):
            cf.simulate_friction(ex.sys, [0.0, 100.0], [200.0], ex.friction)


def test_both_simulators_slide_on_where_the_force_sits_on_the_static_friction():
    # f_s = f_c on a random four-mass chain (property suite, seed 3), the verified design's
    # input: after a breakaway the force exceeds f_s by rounding, so the body accelerates by
    # 1e-16 and its velocity crosses zero again at once.  method='ivp' held it stuck for a
    # sub-step where it slides on, and took a mode that ended where it started for a mode
    # without an end, freezing the whole state for 14 ms: its final position came out
    # 4.1e-3 L off the exact flow's, and the oracle called the design a false success
    sys = cf.mass_spring_chain([167.0179533368835, 1.0, 19.629455351897757, 23.557089850881496],
                               [184.06119283899523, 3687.3223190860363, 139.55871657905138],
                               [1.0, 0.12641357463321187, 1.9650239096933906], actuated=2)
    fr = cf.Friction(static=0.012156103102221812, coulomb=0.012156103102221812)
    data = np.load(__file__.replace("test_simulate.py", "data/boundary_slide.npz"))
    exact = cf.simulate_friction(sys, data["t"], data["u"], fr)
    ivp = cf.simulate_friction(sys, data["t"], data["u"], fr, method="ivp")
    L = 0.0005589288537392043  # the move
    assert np.max(np.abs(ivp.final_state[:4] - exact.final_state[:4])) < 1e-9 * L
    # the exact flow's sticks and breakaways, at the same times (ivp adds instant pairs and
    # 'reversal' steps where it chatters on the boundary before crossing it)
    n = len(exact.events)
    steps = [(t, k) for t, k in ivp.events if k != "reversal"][:n]
    assert [k for _, k in exact.events] == [k for _, k in steps]
    assert np.allclose([t for t, _ in exact.events], [t for t, _ in steps], rtol=0, atol=1e-9)


@pytest.mark.parametrize("general", [False, True])
def test_a_body_at_rest_to_rounding_at_a_sample_is_held_under_rest_velocity(general):
    # 1 kg at 1e-13 m/s under u = f_c (no net force) to t = 1e-3 s, then u = 1.2 N between
    # f_c = 1 and f_s = 1.5: by the Coulomb model as written the body slides on forever
    # (a = 0.2 m/s^2, v(1) ~ 0.2 m/s); with rest_velocity above its speed it is at rest
    # from the sample, held by static friction
    sys = cf.mass_spring_chain([1.0], [])
    friction = cf.Friction(static=1.5, coulomb=1.0)
    if general:  # the same body read as a general plant (friction by name)
        sys = ct.ss(np.asarray(sys.A), np.column_stack([np.asarray(sys.B)] * 2), np.eye(2),
                    0, inputs=["u", "Ff"], outputs=["x", "body"])
        friction = cf.Friction(static=1.5, coulomb=1.0, velocity="body", input="Ff")
    time, inputs, x0 = [0.0, 1e-3, 1.0], [1.0, 1.2], [0.0, 1e-13]
    inputs = np.atleast_2d(inputs) if general else inputs
    slides = cf.friction_response(sys, time, inputs, friction, x0)
    held = cf.friction_response(sys, time, inputs, friction, x0, rest_velocity=1e-12)
    assert slides.final_state[1] == pytest.approx(0.2 * (1.0 - 1e-3), rel=1e-9)
    assert held.final_state[1] == 0.0
    assert held.final_state[0] == pytest.approx(1e-16, rel=1e-6)
    assert (1e-3, "stick") in [(round(t, 12), kind) for t, kind in held.events]
    # a force friction cannot hold is not taken for rest
    pushed = cf.friction_response(sys, time, np.asarray(inputs) * 2.0, friction, x0,
                                  rest_velocity=1e-12)
    assert pushed.final_state[1] > 1.0
    for bad in (-1e-12, np.nan, "slow"):
        with pytest.raises(cf.CtrlfricError, match="rest_velocity"):
            cf.friction_response(sys, time, inputs, friction, x0, rest_velocity=bad)
