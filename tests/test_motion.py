"""General plants (issue 24): any basis, friction on a named body, motion that reverses.

References written here, not taken from the code under test: the paper engine's
minimum time of the same chain, a dense LP with a prescribed schedule, and an
event-driven stick-slip simulation by solve_ivp.
"""

import warnings

import control as ct
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from oracles import random_basis
from scipy.integrate import solve_ivp
from scipy.linalg import expm
from scipy.optimize import linprog

import ctrlfric as cf
from ctrlfric.model.general import general_plant
from ctrlfric.model.motion import GeneralManoeuvre
from ctrlfric.simulation.verify_motion import verify_motion

SLOW = settings(max_examples=6, deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.too_slow])


def _random_chain(draw_masses, draw_springs):
    return cf.mass_spring_chain(draw_masses, draw_springs)


def _with_friction_input(chain):
    """The chain with a second input column that is the friction force on mass 1, and the
    velocity of mass 1 as an output (so that it survives a change of basis)."""
    n = chain.nstates // 2
    A, B = np.asarray(chain.A), np.asarray(chain.B)
    C = np.vstack([np.asarray(chain.C), np.eye(2 * n)[n]])
    return ct.ss(A, np.column_stack([B, B]), C, 0, states=chain.state_labels,
                 inputs=["u", "Ff"], outputs=list(chain.output_labels) + ["body"])


@SLOW
@given(masses=st.lists(st.floats(0.5, 2.0), min_size=1, max_size=3),
       stiffness=st.floats(1.0, 4.0), seed=st.integers(0, 10**6))
def test_a_frictionless_chain_in_any_basis_has_the_chains_minimum_time(masses, stiffness,
                                                                       seed):
    chain = cf.mass_spring_chain(masses, [stiffness] * (len(masses) - 1))
    xf = cf.rigid_translation(chain, 1.0)
    paper = cf.design_rest_to_rest(chain, xf, umax=1, num_samples=40, tf_rtol=1e-10)
    T = random_basis(chain.nstates, seed)
    res = cf.design_rest_to_rest(ct.similarity_transform(chain, T), T @ xf, umax=1,
                                 num_samples=40, tf_rtol=1e-10)
    assert isinstance(res, cf.MotionDesign) and res.success
    assert res.tf == pytest.approx(paper.tf, rel=1e-7)


@settings(max_examples=4, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(masses=st.lists(st.floats(0.5, 2.0), min_size=2, max_size=3),
       stiffness=st.floats(1.0, 4.0), seed=st.integers(0, 10**6))
def test_friction_on_a_named_body_is_read_alike_in_any_basis(masses, stiffness, seed):
    """The minimum time of one schedule (forward from the start, as the paper's chains
    slide) in the chain's basis and in a random one: equal to 1e-7, both verified."""
    plain = cf.mass_spring_chain(masses, [stiffness] * (len(masses) - 1))
    chain = _with_friction_input(plain)
    xf = cf.rigid_translation(plain, 1.0)
    friction = cf.Friction(0.3, 0.2, velocity="body", input="Ff")
    forward = [1] * 24
    here = cf.design_motion(chain, xf, umax=1, friction=friction, num_samples=24,
                            tf_rtol=1e-10, schedule=forward)
    T = random_basis(chain.nstates, seed)
    there = cf.design_motion(ct.similarity_transform(chain, T), T @ xf, umax=1,
                             friction=friction, num_samples=24, tf_rtol=1e-10,
                             schedule=forward)
    assert here.success and there.success
    assert here.tf_certified and there.tf_certified
    assert there.tf == pytest.approx(here.tf, rel=1e-7)
    assert there.method == "given schedule"


def _reference_frictionless_tf(sys, xf, umin, umax, N, lo, hi):
    """Minimum time of the sampled frictionless problem by bisection on a dense LP written
    here (inputs only, states by explicit ZOH propagation)."""
    A, B = np.asarray(sys.A), np.asarray(sys.B)
    n, m = B.shape

    def reaches(tf):
        M = np.zeros((n + m, n + m))
        M[:n, :n], M[:n, n:] = A, B
        E = expm(M * tf / N)
        Phi, Gam = E[:n, :n], E[:n, n:]
        G = np.zeros((n, N * m))
        for k in range(N):
            G = Phi @ G
            G[:, k * m:(k + 1) * m] += Gam
        scale = np.maximum(np.abs(xf), 1e-3)
        res = linprog(np.zeros(N * m), A_eq=G / scale[:, None], b_eq=xf / scale,
                      bounds=[(umin[j], umax[j]) for _ in range(N) for j in range(m)],
                      method="highs", options={"primal_feasibility_tolerance": 1e-9})
        return res.status == 0

    while hi - lo > 1e-9 * hi:
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if reaches(mid) else (mid, hi)
    return hi


def test_two_actuators_with_bounds_per_input():
    """A force at each end of a three-mass chain, |u1| <= 1 and -0.25 <= u2 <= 0.5."""
    chain = cf.mass_spring_chain([1.0, 1.0, 1.0], [2.0, 2.0])
    A = np.asarray(chain.A)
    B = np.zeros((6, 2))
    B[3, 0] = B[5, 1] = 1.0
    sys = ct.ss(A, B, np.eye(6)[:3], 0, inputs=["left", "right"])
    xf = cf.rigid_translation(chain, 1.0)
    res = cf.design_rest_to_rest(sys, xf, umax=[1.0, 0.5], umin=[-1.0, -0.25],
                                 num_samples=30, tf_rtol=1e-10)
    assert isinstance(res, cf.MotionDesign) and res.success
    assert res.inputs.shape == (2, 30) and res.control_labels == ["left", "right"]
    assert res.inputs[1].max() <= 0.5 + 1e-12 and res.inputs[1].min() >= -0.25 - 1e-12
    reference = _reference_frictionless_tf(sys, xf, [-1.0, -0.25], [1.0, 0.5], 30,
                                           0.5 * res.tf, 1.5 * res.tf)
    assert res.tf == pytest.approx(reference, rel=1e-7)
    one = cf.design_rest_to_rest(chain, xf, umax=1, num_samples=30)
    assert res.tf < one.tf  # the second actuator helps


def test_the_paper_chain_with_friction_by_name_matches_the_paper_engine():
    """Where the paper's design never holds the body, the general reading of the same
    chain (friction through its own column) gives its minimum time."""
    chain = cf.mass_spring_chain([1.0, 1.0], 1.0)
    xf = cf.rigid_translation(chain, 1.0)
    paper = cf.design_rest_to_rest(chain, xf, umax=1, num_samples=40,
                                   friction=cf.Friction(0.1, 0.1), tf_rtol=1e-10)
    assert not paper.stuck[1:].any()
    named = cf.design_rest_to_rest(_with_friction_input(chain), xf, umax=1, num_samples=40,
                                   friction=cf.Friction(0.1, 0.1, velocity="body",
                                                        input="Ff"), tf_rtol=1e-10)
    assert named.success
    assert named.tf == pytest.approx(paper.tf, rel=1e-6)


# --- non-collocated plants: an actuator lag on mass 1, friction on mass 2 ----------------

def _lagged_plant(m1, m2, k, tau):
    """States x1, x2, v1, v2, F (the actuator force, dF/dt = (u - F) / tau on mass 1);
    inputs u (the actuator command) and Ff (friction on mass 2)."""
    A = np.zeros((5, 5))
    A[0, 2] = A[1, 3] = 1.0
    A[2, :] = [-k / m1, k / m1, 0, 0, 1 / m1]
    A[3, :] = [k / m2, -k / m2, 0, 0, 0]
    A[4, 4] = -1 / tau
    B = np.zeros((5, 2))
    B[4, 0] = 1 / tau
    B[3, 1] = 1 / m2
    return ct.ss(A, B, np.eye(5), 0, states=["x1", "x2", "v1", "v2", "F"], inputs=["u", "Ff"])


def _reference_reach(sys, tf, N, modes, umax, fc, fs, xf, floor, points=64):
    """A dense LP written here, for mass 2 of :func:`_lagged_plant` on a prescribed
    schedule: inputs only, states by explicit propagation (sliding: friction -mode f_c;
    stuck: v2's row zeroed), at ``points`` points of every interval: mode * v2 >= floor
    while sliding, |force on mass 2| <= f_s while stuck; v2 = 0 where the mode changes,
    the force >= f_s in the new sense where a run starts.  True where it reaches."""
    A, B = np.asarray(sys.A), np.asarray(sys.B)
    n = A.shape[0]
    Bu, bf = B[:, :1], B[:, 1]
    As, Bs = A.copy(), Bu.copy()
    As[3] = 0.0
    Bs[3] = 0.0
    taus = tf / N * np.arange(1, points + 1) / points

    def flows(Am, Bm):
        out = []
        for tau in taus:
            M = np.zeros((n + Bm.shape[1], n + Bm.shape[1]))
            M[:n, :n], M[:n, n:] = Am, Bm
            E = expm(M * tau)
            out.append((E[:n, :n], E[:n, n:]))
        return out

    slide = flows(A, np.column_stack([Bu, bf]))
    stuck = flows(As, np.column_stack([Bs, np.zeros(n)]))
    force = A[3] / bf[3]  # the force on mass 2 other than friction (no input enters it)
    G, h = np.zeros((n, N)), np.zeros(n)  # x_k = G u + h
    ub, ub_rhs, eq, eq_rhs = [], [], [], []
    for k in range(N):
        mode = modes[k]
        if mode != 0 and (k == 0 or modes[k - 1] != mode):  # breakaway
            ub.append(-mode * force @ G)
            ub_rhs.append(mode * force @ h - fs)
        if mode == 0:
            ub += [force @ G, -force @ G]
            ub_rhs += [fs - force @ h, fs + force @ h]
        for j, (Phi, Gam) in enumerate(stuck if mode == 0 else slide):
            Gj = Phi @ G
            Gj[:, k] += Gam[:, 0]
            hj = Phi @ h + (0.0 if mode == 0 else Gam[:, 1] * (-mode * fc))
            last = j == points - 1
            if mode == 0:
                ub += [force @ Gj, -force @ Gj]
                ub_rhs += [fs - force @ hj, fs + force @ hj]
            elif not last or (k + 1 < N and modes[k + 1] == mode):
                ub.append(-mode * Gj[3])
                ub_rhs.append(mode * hj[3] - floor)
        G, h = Gj, hj
        if k + 1 < N and modes[k + 1] != mode:
            eq.append(G[3])
            eq_rhs.append(-h[3])
    scale = np.maximum(np.abs(xf), 1e-3)
    A_eq = np.vstack([G / scale[:, None]] + ([np.array(eq)] if eq else []))
    b_eq = np.r_[(xf - h) / scale, eq_rhs]
    res = linprog(np.zeros(N), A_ub=np.array(ub) if ub else None,
                  b_ub=np.array(ub_rhs) if ub else None, A_eq=A_eq, b_eq=b_eq,
                  bounds=[(-umax, umax)] * N, method="highs",
                  options={"primal_feasibility_tolerance": 1e-9})
    return res.status == 0


def _event_simulation(sys, time, inputs, fc, fs):
    """Mass 2's stick-slip, written here with solve_ivp: sliding with -f_c sgn(v2), stuck
    with v2's row zeroed until the other forces on it exceed f_s."""
    A, B = np.asarray(sys.A), np.asarray(sys.B)
    x = np.zeros(A.shape[0])
    mode = 0
    for k in range(len(inputs)):
        t, end = time[k], time[k + 1]
        while t < end - 1e-15:
            u = inputs[k]

            def rhs(_, y, mode=mode, u=u):
                dy = A @ y + B[:, 0] * u
                if mode == 0:
                    dy[3] = 0.0
                    return dy
                return dy + B[:, 1] * (-mode * fc)

            def other(y, u=u):
                return (A[3] @ y) / B[3, 1]

            if mode == 0:
                event = lambda _, y: fs - abs(other(y))  # noqa: E731
            else:
                event = lambda _, y, mode=mode: mode * y[3]  # noqa: E731
            event.terminal, event.direction = True, -1
            sol = solve_ivp(rhs, (t, end), x, method="DOP853", rtol=1e-12, atol=1e-15,
                            events=event)
            x = sol.y[:, -1].copy()
            if sol.status == 1 and sol.t_events[0].size and sol.t_events[0][0] > t:
                t = float(sol.t_events[0][0])
                x = sol.y_events[0][0].copy()
                f = other(x)
                if mode == 0:
                    mode = 1 if f > 0 else -1
                else:
                    x[3] = 0.0
                    mode = 0 if abs(f) <= fs else (1 if f > 0 else -1)
            else:
                t = end
    return x


@settings(max_examples=4, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(m1=st.floats(0.5, 2.0), m2=st.floats(0.5, 2.0), k=st.floats(2.0, 6.0),
       tau=st.floats(0.05, 0.3), fc=st.floats(0.05, 0.2))
def test_a_lagged_actuator_with_friction_on_another_mass(m1, m2, k, tau, fc):
    sys = _lagged_plant(m1, m2, k, tau)
    fs = 1.5 * fc
    xf = np.array([1.0, 1.0, 0, 0, 0])
    N = 24
    res = cf.design_motion(sys, xf, umax=1, num_samples=N, tf_rtol=1e-6,
                           friction=cf.Friction(fs, fc, velocity="v2", input="Ff"))
    assert res.success, res.message
    modes = list(res.schedule.modes)
    # the reference's rows hold at every one of 64 points an interval, with a velocity
    # floor above the design's (1e-6 L / T): it is the design's LP with more rows, so where
    # the design's schedule cannot reach, it cannot either
    floor = 1e-4 / res.tf
    assert not _reference_reach(sys, res.tf_lower * (1 - 1e-6), N, modes, 1.0, fc, fs, xf,
                                floor)
    # with the rows at the samples only it is looser than the design's: it reaches at tf
    assert _reference_reach(sys, res.tf * (1 + 1e-6), N, modes, 1.0, fc, fs, xf, 0.0,
                            points=1)
    # the test's own stick-slip simulation of the design's input reaches the target
    final = _event_simulation(sys, res.time, res.inputs[0], fc, fs)
    scale = res.manoeuvre.state_scale
    assert np.max(np.abs(final - xf) / scale) < 1e-5


# --- the motor of Christiansen, Maurer and Zirn ------------------------------------------

def motor_plant():
    m1, m2, k, KF, KS, L, R = 1.03, 0.56, 2400.0, 12.0, 12.0, 2e-3, 2.0
    A = np.array([[0, 1, 0, 0, 0], [-k / m1, 0, k / m1, 0, KF / m1], [0, 0, 0, 1, 0],
                  [k / m2, 0, -k / m2, 0, 0], [0, -KS / L, 0, 0, -R / L]])
    B = np.array([[0, 0], [0, 1 / m1], [0, 0], [0, 0], [1 / L, 0]])
    return ct.ss(A, B, np.eye(5), 0, states=["x1", "v1", "x2", "v2", "I"], inputs=["U", "Ff"])


def test_the_motor_is_designed_with_a_stuck_start():
    """The voltage builds the current before the force breaks the motor mass away."""
    res = cf.design_rest_to_rest(motor_plant(), [0.01, 0, 0.01, 0, 0], umax=3,
                                 friction=cf.Friction(2.1, 2.1, velocity="v1", input="Ff"),
                                 num_samples=40)
    assert isinstance(res, cf.MotionDesign) and res.success
    assert res.stuck_intervals and res.stuck_intervals[0][0] == 0.0
    assert res.verification.nonlinear_scaled_error < 1e-6
    assert 0.08 < res.tf < 0.1


def test_reversing_beats_forward_where_the_frictionless_optimum_reverses():
    """With little friction the motor's fastest input moves the motor mass backwards (as
    the frictionless optimum does); the forward-only design is slower, and the stick-slip
    simulation of the reversing input reverses where its schedule says."""
    friction = cf.Friction(0.1, 0.1, velocity="v1", input="Ff")
    args = dict(final_state=[0.01, 0, 0.01, 0, 0], umax=3, friction=friction, num_samples=40,
                tf_rtol=1e-6)
    forward = cf.design_motion(motor_plant(), **args)
    reverse = cf.design_motion(motor_plant(), motion="any", milp_samples=10, **args)
    assert forward.success and reverse.success
    assert not forward.reversal_times and len(reverse.reversal_times) == 2
    assert reverse.tf < forward.tf * (1 - 1e-3)
    assert reverse.milp is not None and reverse.milp_tf_lower <= reverse.milp["tf"]
    simulated = [t for t, kind in reverse.verification.nonlinear_events if kind == "reversal"]
    assert len(simulated) == 2
    assert np.allclose(simulated, reverse.reversal_times, atol=reverse.dt)


# --- verification is a check that fails ---------------------------------------------------

def test_the_verification_fails_a_perturbed_input_and_a_wrong_schedule():
    sys = _lagged_plant(1.0, 1.0, 4.0, 0.1)
    friction = cf.Friction(0.15, 0.1, velocity="v2", input="Ff")
    res = cf.design_motion(sys, [1, 1, 0, 0, 0], umax=1, friction=friction, num_samples=30)
    assert res.success
    man = res.manoeuvre
    bad = res.inputs.copy()
    bad[0, len(bad[0]) // 2] *= 0.98
    check = verify_motion(man, res.time, bad, res.schedule.array())
    assert not check.passed
    assert any(f.startswith("linear final state") for f in check.failures)
    assert any(f.startswith("stick-slip final state") for f in check.failures)
    wrong = -res.schedule.array()
    check = verify_motion(man, res.time, res.inputs, wrong)
    assert any(f.startswith("travel against the schedule") for f in check.failures)


def test_the_general_simulator_agrees_with_the_collocated_one():
    chain = cf.mass_spring_chain([1.0, 2.0], 3.0)
    t = np.linspace(0, 3, 31)
    u = np.where(t[:-1] < 1.0, 2.0, -0.5)
    old = cf.friction_response(chain, t, u, cf.Friction(0.6, 0.4))
    named = cf.friction_response(_with_friction_input(chain), t, u,
                                 cf.Friction(0.6, 0.4, velocity="v1", input="Ff"))
    assert [k for _, k in named.events] == [k for _, k in old.events]
    np.testing.assert_allclose(named.final_state, old.final_state, atol=1e-12)


# --- schedules ------------------------------------------------------------------------------

def test_schedule_runs_reversals_and_moves():
    s = cf.MotionSchedule([0, 1, 1, -1, -1, 0, 1])
    assert s.runs() == [(0, 0, 1), (1, 1, 3), (-1, 3, 5), (0, 5, 6), (1, 6, 7)]
    assert s.reversal_times(7.0) == [3.0, 6.0]
    assert s.stuck_intervals(7.0) == [(0.0, 1.0), (5.0, 6.0)]
    assert s.moved(2, 1).runs()[2] == (-1, 4, 5)
    assert s.moved(2, 2) is None  # the forward run of two would grow into the next
    with pytest.raises(cf.CtrlfricError, match="forward"):
        cf.MotionSchedule([2, 0])


# --- bad input -------------------------------------------------------------------------------

@pytest.mark.parametrize("friction, kwargs, error, match", [
    (cf.Friction(1, 1, velocity="v1", input="F"), {}, cf.ModelError, "not an input"),
    (cf.Friction(1, 1, velocity="w", input="Ff"), {}, cf.ModelError, "neither a state"),
    (cf.Friction(1, 1, velocity="I", input="Ff"), {}, cf.ModelError, "accelerate its body"),
    (cf.Friction(1, 1, velocity="v1", input="Ff"), {"umax": [3, 3]}, cf.CtrlfricError,
     "one value per control"),
    (cf.Friction(1, 1, velocity="v1", input="Ff"), {"final_state": [0.01, 0, 0, 0, 0]},
     cf.CtrlfricError, "not an equilibrium"),
    (cf.Friction(1, 1, velocity="v1", input="Ff"), {"motion": "sideways"}, cf.CtrlfricError,
     "motion must be"),
    (cf.Friction(1, 1, velocity="v1", input="Ff"), {"desensitize": "k"}, cf.CtrlfricError,
     "not available"),
])
def test_bad_general_plants_get_clear_errors(friction, kwargs, error, match):
    args = dict(final_state=[0.01, 0, 0.01, 0, 0], umax=3, num_samples=20)
    args.update(kwargs)
    with pytest.raises(error, match=match):
        cf.design_rest_to_rest(motor_plant(), friction=friction, **args)


def test_a_frictional_body_needs_a_position():
    """Two masses in relative coordinates (deflection, v1, v2): no state or combination is
    the position of mass 1, so friction cannot tell where it sticks."""
    k, m1, m2 = 2.0, 1.0, 1.0
    A = np.array([[0, -1, 1], [k / m1, 0, 0], [-k / m2, 0, 0]])
    B = np.array([[0, 0], [1 / m1, 1 / m1], [0, 0]])
    sys = ct.ss(A, B, np.eye(3), 0, states=["d", "v1", "v2"], inputs=["u", "Ff"])
    with pytest.raises(cf.ModelError, match="not the derivative of a position"):
        general_plant(sys, cf.Friction(1, 1, velocity="v1", input="Ff"))


def test_an_uncontrollable_plant_is_refused_with_its_modes():
    sys = ct.ss(np.diag([-1.0, -2.0]), [[1.0], [0.0]], np.eye(2), 0)
    with pytest.raises(cf.ModelError, match=r"not controllable.*-2"):
        general_plant(sys)


def test_a_stiff_chain_in_a_random_basis_is_controllable_and_designed():
    # a 1 : 42 : 0.12 kg chain on 249 and 15230 N/m pushed at its middle mass, in a random
    # basis (the property suite's --bases profile): the plain PBH test called its 353 rad/s
    # mode uncontrollable (1e-9 of the largest singular value, in units where the springs
    # dwarf the input); the balanced test keeps it, and the general path's minimum time is
    # the paper engine's on the chain itself
    chain = cf.mass_spring_chain([1.0, 42.424313179257325, 0.12243279745759238],
                                 [249.41896583269886, 15230.042376457219], actuated=1)
    xf = cf.rigid_translation(chain, -0.012589254117941675)
    T = random_basis(chain.nstates, 0)
    moved = ct.similarity_transform(ct.ss(chain.A, chain.B, np.eye(6), 0), T)
    assert general_plant(moved).B.shape == (6, 1)
    kw = dict(umax=9.275540410741542, num_samples=116)
    paper = cf.design_rest_to_rest(chain, xf, **kw)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", cf.SamplingWarning)
        there = cf.design_motion(moved, T @ xf, **kw)
    assert paper.success and there.success
    assert there.tf == pytest.approx(paper.tf, rel=1e-6)
    # still refused where the input truly cannot move a mode (the test above)
    with pytest.raises(cf.ModelError, match="not controllable"):
        general_plant(ct.ss(np.diag([-1.0, -2.0]), [[1.0], [0.0]], np.eye(2), 0))


def test_a_general_design_too_long_to_simulate_is_refused_not_crashed():
    # a stiff chain on 24 samples (each longer than its 0.044 s period): its stick-slip
    # check needs more sub-steps than a limit of 10 allows, which is a refusal of the
    # package's kind (as for the paper's chains), not a bare CtrlfricError
    plain = cf.mass_spring_chain([1.0, 1.0], 1e4)
    chain = _with_friction_input(plain)
    friction = cf.Friction(0.3, 0.2, velocity="body", input="Ff")
    with cf.config.use(**{"simulate.max_substeps": 10}), warnings.catch_warnings():
        warnings.simplefilter("ignore", cf.SamplingWarning)
        with pytest.raises(cf.VerificationError, match="cannot be verified.*sub-steps"):
            cf.design_motion(chain, cf.rigid_translation(plain, 1.0), umax=1,
                             friction=friction, num_samples=24, schedule=[1] * 24)


def test_the_friction_input_must_push_its_body_forward():
    sys = motor_plant()
    B = np.asarray(sys.B).copy()
    B[1, 1] *= -1
    flipped = ct.ss(sys.A, B, sys.C, sys.D, states=sys.state_labels, inputs=sys.input_labels)
    with pytest.raises(cf.ModelError, match="accelerate its body"):
        GeneralManoeuvre(flipped, [0.01, 0, 0.01, 0, 0], umax=3,
                         friction=cf.Friction(1, 1, velocity="v1", input="Ff"))


def test_the_motor_without_names_is_not_misread():
    """Friction without names on the motor (whose input enters the current) is refused
    with the names to give, not designed with the current as a velocity."""
    sys = motor_plant()
    one_input = ct.ss(sys.A, np.asarray(sys.B)[:, :1], sys.C, 0, states=sys.state_labels)
    assert one_input.state_labels == ["x1", "v1", "x2", "v2", "I"]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(cf.ModelError, match="velocity='v1', input='Ff'"):
            cf.design_rest_to_rest(one_input, [0.01, 0, 0.01, 0, 0], umax=3,
                                   friction=cf.Friction(2.1, 2.1))


@settings(max_examples=8, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(masses=st.lists(st.floats(0.1, 10.0), min_size=1, max_size=4),
       stiffness=st.floats(1e2, 1e6), seed=st.integers(0, 10**6))
def test_the_scales_of_a_chain_do_not_depend_on_its_basis(masses, stiffness, seed):
    """``T`` is the chain's own in a random basis (the Markov parameters it was read from
    lost every digit there: 2e5 s for 3 s), and an error of ``D_i`` in any one state moves
    no position by more than ``L`` within ``T`` (an independent propagation in the
    chain's basis at 800 points; 2 % for the scale's own grid of 16 points a period of
    the fastest mode, which sees a peak to cos(pi / 16))."""
    chain = cf.mass_spring_chain(masses, [stiffness] * (len(masses) - 1))
    nx = chain.nstates
    A = np.asarray(chain.A, float)
    plain = ct.ss(A, chain.B, np.eye(nx), 0)
    xf = cf.rigid_translation(chain, 0.01)
    here = GeneralManoeuvre(plain, xf, umax=2.0)
    Tb = random_basis(nx, seed)
    there = GeneralManoeuvre(ct.similarity_transform(plain, Tb), Tb @ xf, umax=2.0)
    assert there.time_scale == pytest.approx(here.time_scale, rel=1e-5)
    if len(masses) == 1:  # a step of u on one mass: L = u t^2 / (2 m)
        assert here.time_scale == pytest.approx(np.sqrt(2 * masses[0] * 0.01 / 2.0), rel=1e-5)
    Ti = np.linalg.inv(Tb)
    times = np.linspace(0.0, there.time_scale, 801)
    for i, D in enumerate(there.state_scale):
        error = Ti[:, i] * D  # the unit error of state i, in the chain's coordinates
        moved = max(np.abs((expm(A * t) @ error)[:nx // 2]).max() for t in times)
        assert moved <= 0.01 * 1.02


def test_a_light_mass_in_a_random_basis_meets_its_target_in_the_chains_coordinates():
    # the property suite's --bases profile (seed 7): a 79 kg mass pushed through a 0.18 kg
    # one; the reach of the light mass's velocity (10 m/s) had been the state scale, so the
    # design's 1e-9 check stood for 1.4e-6 L in the chain's own coordinates
    from oracles import Case, classify_in_basis

    case = Case(masses=[79.43282347242814, 0.18095882151306517], springs=[1000.0],
                dampers=[1.3567174717918047], actuated=1, distance=0.0017856487602815158,
                umax=7.724515041489234, static=0.0, coulomb=0.0, positive=False,
                desensitize=None, num_samples=60)
    for seed in range(2):
        outcome, detail, res, _ = classify_in_basis(case, seed)
        assert outcome == "verified", detail
        assert res.tf_certified


def test_a_stiff_chain_in_a_random_basis_is_designed_on_accurate_flows():
    # 1 : 1.23 kg on 4.3e5 N/m, N = 45: expm of the matrix as given missed one interval's
    # flow by 1e-5 of its size, and the stick-slip check refused a design 3e-6 L off its
    # target; before the time scale was read from step responses, the search had refused at
    # t_f = 1e5 s.  Judged in the chain's coordinates (tests/oracles.py)
    from oracles import Case, classify_in_basis

    case = Case(masses=[1.0, 1.228888839287456], springs=[434744.2981958065], dampers=[0.0],
                actuated=1, distance=-0.5239583902256473, umax=7.678292324243497,
                static=0.0, coulomb=0.0, positive=False, desensitize=None, num_samples=45)
    outcome, detail, res, _ = classify_in_basis(case, 4)
    assert outcome == "verified", detail
    # the LP's final rows are on the inputs: the input's own final state meets them to
    # the flows' accuracy (3e-8 of D), not to the state equations' summed residuals
    assert res.verification.linear_error < 1e-7


def test_a_weakly_moved_mode_is_controllable_and_a_decoupled_one_is_not():
    # a 19 kg mass pushed through a 9.3 N s/m damper moves its 300 rad/s mode by 5e-10 of
    # the PBH matrix's size in a random basis (it had been refused at 1e-9); a decoupled
    # mode reads 1e-17 in any basis and is still refused
    from ctrlfric.model.general import controllable

    chain = cf.mass_spring_chain([19.01004370229519, 1.0, 0.1694004121147944,
                                  5.870913157305731],
                                 [622.2988787968147, 9044.479655146844, 5366.997183505604],
                                 dampers=[0.04717417478503643, 9.33254300796991,
                                          0.08500753181727083])
    A, B = np.asarray(chain.A, float), np.asarray(chain.B, float)
    for seed in range(20):
        Tb = random_basis(8, seed)
        assert controllable(Tb @ A @ np.linalg.inv(Tb), Tb @ B) == []
    spare = np.zeros((10, 10))
    spare[:8, :8], spare[8:, 8:] = A, [[0.0, 1.0], [-300.0**2, -0.1]]
    Bs = np.r_[B.ravel(), 0.0, 0.0][:, None]
    for seed in range(5):
        Tb = random_basis(10, seed)
        lost = controllable(Tb @ spare @ np.linalg.inv(Tb), Tb @ Bs)
        assert len(lost) == 2 and abs(abs(lost[0].imag) - 300.0) < 1e-3
    # the 1441 rad/s mode of a 5-mass chain on a 6e5 N/m spring reads 6e-13 to 1e-11
    five = cf.mass_spring_chain([0.3125264489605366, 0.4234711735036498, 0.3406094133544549,
                                 0.7340139068276935, 0.49286889513686943],
                                [473.76374508529614, 35178.029488811, 362.1853937258111,
                                 612083.9042231234],
                                dampers=[0.015857094049456417, 0.20634310682594054,
                                         0.3125264489605366, 1.2042736489038428], actuated=1)
    A, B = np.asarray(five.A, float), np.asarray(five.B, float)
    for seed in range(3):
        Tb = random_basis(10, seed)
        assert controllable(Tb @ A @ np.linalg.inv(Tb), Tb @ B) == []


def test_a_stalled_dual_simplex_hands_the_schedule_lp_to_the_interior_point(monkeypatch):
    """The dual simplex gets ``SIMPLEX_ITERATIONS_PER_SIZE`` iterations per row and column
    (it had stalled for a whole 60 s budget on one schedule LP it solves in 1,100
    iterations next door); capped at a few, the interior point answers with the same
    reach measure."""
    import ctrlfric._lp.schedule as schedule_lp

    chain = cf.mass_spring_chain([1.0, 2.0], 50.0)
    man = GeneralManoeuvre(chain, cf.rigid_translation(chain, 0.01), umax=1.0,
                           friction=cf.Friction(0.2, 0.1))
    forward = cf.MotionSchedule.constant(1, 30)
    sigmas = []
    for tf in (0.3, 1.5):  # out of reach, and within it
        free = schedule_lp.ScheduleLP(man)._solve_once(tf, 30, forward, None)[0]
        seen = []

        def recorded(*args, run=schedule_lp.run_standard, seen=seen, **kw):
            out = run(*args, **kw)
            seen.append(out.status)
            return out

        with monkeypatch.context() as patch:
            patch.setattr(schedule_lp, "SIMPLEX_ITERATIONS_PER_SIZE", 1e-3)
            patch.setattr(schedule_lp, "run_standard", recorded)
            capped = schedule_lp.ScheduleLP(man)._solve_once(tf, 30, forward, None)[0]
        assert seen[0] == "failed" and len(seen) == 2  # the simplex stopped, then the IPM
        assert capped == pytest.approx(free, abs=1e-8)
        sigmas.append(capped)
    assert sigmas[0] > 1e-3 and sigmas[1] <= schedule_lp.FEASIBLE_SIGMA


def test_a_general_search_out_of_time_gives_advice_it_can_take():
    """design_motion has no ``solver=``: its time-limit message names the config key and
    ``num_samples``, not the paper engine's solvers."""
    chain = cf.mass_spring_chain([1.0, 2.0], 50.0)
    with cf.config.use(**{"design.max_seconds": 1e-6}), \
            pytest.raises(cf.SolverError, match="motion search stopped at its time limit") as err:
        cf.design_motion(chain, cf.rigid_translation(chain, 0.01), umax=1.0,
                         friction=cf.Friction(0.2, 0.1), num_samples=30)
    assert "design.max_seconds" in str(err.value) and "num_samples" in str(err.value)
    assert "solver=" not in str(err.value)


def test_a_design_that_fails_its_verification_is_not_certified():
    chain = cf.mass_spring_chain([1.0, 2.0], 50.0)
    kw = dict(umax=1.0, num_samples=30)
    xf = cf.rigid_translation(chain, 0.01)
    good = cf.design_motion(ct.ss(chain.A, chain.B, np.eye(4), 0), xf, **kw)
    assert good.success and good.tf_certified
    with cf.config.use(**{"verify.linear_rtol": 1e-30}), \
            pytest.warns(cf.VerificationWarning):
        bad = cf.design_motion(ct.ss(chain.A, chain.B, np.eye(4), 0), xf, **kw)
        paper = cf.design_rest_to_rest(chain, xf, **kw)
    assert not bad.success and not bad.tf_certified
    assert bad.tf == pytest.approx(good.tf, rel=1e-12)  # the same bracket, not certified
    assert not paper.success and not paper.tf_certified


def test_the_schedule_lp_retries_without_presolve_where_highs_fails(monkeypatch):
    """HiGHS answered "Solve error" by both methods on one schedule LP that it solves
    without presolve: the LP is tried a third time that way before the search gives up."""
    import ctrlfric._lp.schedule as schedule_lp
    from ctrlfric._lp.backends.standard_form import LPOutcome

    chain = cf.mass_spring_chain([1.0, 2.0], 50.0)
    man = GeneralManoeuvre(chain, cf.rigid_translation(chain, 0.01), umax=1.0,
                           friction=cf.Friction(0.2, 0.1))
    forward = cf.MotionSchedule.constant(1, 30)
    free = schedule_lp.ScheduleLP(man)._solve_once(1.5, 30, forward, None)[0]
    real = schedule_lp.solve_standard
    calls = []

    def flaky(lp, tol, presolve=True, **kw):
        calls.append(presolve)
        if presolve:
            return LPOutcome("failed", None, np.nan, "(HiGHS Status 4: Solve error)", 0)
        return real(lp, tol, presolve=presolve, **kw)

    monkeypatch.setattr(schedule_lp, "solve_standard", flaky)
    assert schedule_lp.ScheduleLP(man)._solve_once(1.5, 30, forward, None)[0] == \
        pytest.approx(free, abs=1e-8)
    assert calls == [True, True, False]
    monkeypatch.setattr(schedule_lp, "solve_standard",
                        lambda lp, tol, **kw: LPOutcome("failed", None, np.nan, "Solve error", 0))
    with pytest.raises(cf.SolverError, match="HiGHS failed on the schedule LP"):
        schedule_lp.ScheduleLP(man)._solve_once(1.5, 30, forward, None)


def test_a_stiff_chain_with_friction_is_read_in_any_basis():
    # the --bases profile (seed 11): a 70 kg mass on a 7e5 N/m spring, |A| = 1e7 in a
    # random basis; its body's position row had a residual of 1e-9 of |c_v| (eps |A| |c_q|)
    # and was refused as "not the derivative of a position", and holding the rigid
    # translation with u = 0 read 2e-9 N, "outside the bounds" of [-umax, 0]
    from oracles import Case, in_random_basis

    case = Case(masses=[69.67687449407785, 1.000002302587744, 1.0, 1.0000000000000022,
                        9.33254300796991, 0.6309573444801932],
                springs=[711481.6736188577, 100.0023026116027, 358797.6710515394,
                         358797.6710515394, 10242.997394022572],
                dampers=[0.11703832423677597, 0.6309573444801932, 1.739281695557546,
                         5.168839706029062, 1.5781603108648035], actuated=0, distance=-1.0,
                umax=27.369930548539582, static=1.5, coulomb=1.0, positive=True,
                desensitize=None, num_samples=100)
    xf = np.r_[np.full(6, -1.0), np.zeros(6)]
    for seed in range(15, 30):
        sys, Tb, friction = in_random_basis(case, seed)
        man = GeneralManoeuvre(sys, Tb @ xf, umax=0.0, umin=-case.umax, friction=friction)
        # the position row is the pushed mass's position, read back in the chain's basis
        # (to 1e-7: the row is found by least squares against |A| = 1e7)
        assert man.plant.position_row @ Tb == pytest.approx(np.eye(12)[0], abs=1e-7)
    spring = ct.ss([[0.0, 1.0], [-4.0, 0.0]], [[0.0], [1.0]], np.eye(2), 0)
    with pytest.raises(cf.CtrlfricError, match="outside the bounds"):  # needs u = 4
        GeneralManoeuvre(spring, [1.0, 0.0], umax=1.0)


def test_the_schedule_lp_written_on_the_inputs_holds_every_row_on_the_true_states():
    # the schedule LP has no state variables (its rows are the states' affine functions of
    # the inputs): its input, propagated here by the continuous model of each mode (expm
    # of the augmented matrix, not the LP's flows), must meet the target, keep the body
    # forward at the samples of its sliding runs, at rest where the mode changes, and
    # held by friction (|u_s| <= f_s) on its stuck intervals, at the LP's own t_f
    from ctrlfric._lp.schedule import ScheduleLP
    from ctrlfric.model.schedule import MotionSchedule

    chain = cf.mass_spring_chain([1.0, 0.7, 1.3, 0.9], [400.0, 250.0, 600.0])
    xf = cf.rigid_translation(chain, 0.02)
    friction = cf.Friction(3.0, 2.0)
    man = GeneralManoeuvre(chain, xf, umax=20.0, friction=friction)
    lp = ScheduleLP(man)
    N, tf = 80, 0.6
    modes = np.r_[np.ones(30, int), np.zeros(12, int), np.ones(38, int)]
    schedule = MotionSchedule(modes)
    program = lp.build(tf, N, schedule)
    assert program.c.size == N + 1  # the inputs and sigma: no state variables
    sol = None
    for t in tf * (1.0 + 0.05 * np.arange(20)):  # the first t_f of the schedule that reaches
        sol = lp.solve(t, N, schedule)
        if sol is not None:
            break
    assert sol is not None
    plant = man.plant
    n = plant.nstates
    A, B, bf = plant.A, plant.B, plant.friction_column
    P = np.eye(n) - np.outer(bf, plant.velocity_row) / plant.gain
    dt = sol.tf / N
    x = np.asarray(man.initial_state, float)
    xs = [x]
    for k in range(N):
        stuck = modes[k] == 0
        Am, Bm = (P @ A, P @ B) if stuck else (A, np.column_stack([B, bf]))
        drive = sol.inputs[:, k] if stuck else np.r_[sol.inputs[:, k], -friction.coulomb]
        E = expm(np.block([[Am, Bm], [np.zeros((Bm.shape[1], n + Bm.shape[1]))]]) * dt)
        x = E[:n, :n] @ x + E[:n, n:] @ drive
        xs.append(x)
    X = np.column_stack(xs)
    assert np.allclose(X, sol.states, rtol=0, atol=1e-9 * np.abs(X).max())
    assert man.scaled_error(X[:, -1]) < 1e-7
    v = plant.velocity_row @ X
    speed = 0.02 / sol.tf
    changes = np.flatnonzero(np.diff(modes)) + 1
    assert np.abs(v[changes]).max() < 1e-7 * speed
    sliding = [k for k in range(1, N) if modes[k] == modes[k - 1] == 1]
    assert v[sliding].min() > -1e-9 * speed
    force = [plant.applied_force(X[:, k], sol.inputs[:, k]) for k in range(30, 42)]
    assert np.max(np.abs(force)) <= friction.static * (1 + 1e-6)


def test_the_schedule_lp_keeps_its_time_limit_over_every_round_and_attempt(monkeypatch):
    # one reach call had run 12 cut rounds of 3 HiGHS attempts, each with the whole time
    # left: 113 s for a 60 s limit on a 20-mass chain.  The limit now bounds the call: a
    # limit already spent raises OutOfTime (a SolverError) before HiGHS is started
    from ctrlfric._lp import schedule as module
    from ctrlfric._lp.budget import OutOfTime
    from ctrlfric.model.schedule import MotionSchedule

    chain = cf.mass_spring_chain([1.0, 0.7], [400.0])
    man = GeneralManoeuvre(chain, cf.rigid_translation(chain, 0.02), umax=20.0,
                           friction=cf.Friction(3.0, 2.0))
    lp = module.ScheduleLP(man)
    schedule = MotionSchedule.constant(1, 40)
    calls = []
    real = module.run_standard
    monkeypatch.setattr(module, "run_standard",
                        lambda *a, **kw: calls.append(kw["time_limit"]) or real(*a, **kw))
    with pytest.raises(OutOfTime, match="time limit"):
        lp.reach(0.5, 40, schedule, time_limit=-1.0)
    assert calls == []
    sigma, _ = lp.reach(0.5, 40, schedule, time_limit=30.0)
    assert np.isfinite(sigma) and calls and all(0 < left <= 30.0 for left in calls)
    assert calls == sorted(calls, reverse=True)  # each round gets what is left


def test_a_violated_sliding_interval_is_cut_at_its_spread_and_a_creeping_one_deeper():
    from ctrlfric._lp.schedule import CREEP_DIP, SPREAD, sign_cut_limit

    floor = 1e-7
    assert sign_cut_limit(np.array([200.0, -0.6]) * floor, floor) == -0.5 * floor
    assert sign_cut_limit(np.array([50.0, -5.0]) * floor, floor) == -CREEP_DIP * floor
    # the cuts of one solution of a 4-mass chain: every interval cut holds the spread
    from ctrlfric._lp.schedule import ScheduleLP
    from ctrlfric.model.schedule import MotionSchedule

    chain = cf.mass_spring_chain([1.0, 0.7, 1.3, 0.9], [400.0, 250.0, 600.0])
    man = GeneralManoeuvre(chain, cf.rigid_translation(chain, 0.02), umax=20.0,
                           friction=cf.Friction(3.0, 2.0))
    lp = ScheduleLP(man)
    N, schedule = 80, MotionSchedule.constant(1, 80)
    tf = next(t for t in 0.5 * 1.05 ** np.arange(30)
              if lp._solve_once(t, N, schedule, None)[0] <= 1e-9)
    sigma, x = lp._solve_once(tf, N, schedule, None)
    added = lp.add_cuts(tf, N, schedule, x)
    assert added > 0  # this solution rides the floor between its points
    cut = [fracs for fracs in lp.cuts.values() if fracs]
    assert cut and all({round(f, 9) for f in SPREAD} <= fracs for fracs in cut)
