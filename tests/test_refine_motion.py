"""Exact switch and reversal times of general designs (ctrlfric.refine_motion), against
closed forms, the published voice-coil motor solution and the tests' own simulation."""

import copy
from types import SimpleNamespace

import control as ct
import numpy as np
import pytest
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st
from test_motion import _event_simulation, _lagged_plant, motor_plant

import ctrlfric as cf
from ctrlfric._lp.schedule_search import reversed_schedule
from ctrlfric.model.schedule import MotionSchedule
from ctrlfric.refine_motion import _merged, _verified, motion_structure


def _sliding_mass(m):
    """One mass; inputs u (the control) and Ff (the friction force on it)."""
    return ct.ss([[0, 1], [0, 0]], [[0, 0], [1 / m, 1 / m]], np.eye(2), 0, states=["x", "v"],
                 inputs=["u", "Ff"])


@pytest.mark.parametrize("m, u, fc, L", [(1.0, 1.0, 0.3, 1.0), (2.0, 5.0, 1.0, 1e-3)])
def test_a_mass_with_friction_by_name_gets_the_closed_form_switch(m, u, fc, L):
    """Accelerate at (u - f_c) / m, brake at (u + f_c) / m: the switch and the final time in
    closed form, from a design whose switch falls inside a sample interval."""
    a1, a2 = (u - fc) / m, (u + fc) / m
    t1 = np.sqrt(2 * L * a2 / (a1 * (a1 + a2)))
    tf = t1 * (1 + a1 / a2)
    res = cf.design_motion(_sliding_mass(m), [L, 0.0], umax=u, num_samples=21,
                           friction=cf.Friction(1.2 * fc, fc, velocity="v", input="Ff"))
    ref = cf.refine(res)
    assert ref.success, ref.message
    assert ref.tf == pytest.approx(tf, rel=1e-9)
    assert ref.switch_times[0] == pytest.approx([t1], rel=1e-9)
    assert ref.segment_inputs[0].tolist() == [u, -u]
    assert ref.reversal_times == [] and ref.stuck_intervals == []
    assert res.tf - res.dt <= ref.tf <= res.tf  # the sampling gap: at most one interval


#: the published time-optimal voltage of the motor (Christiansen, Maurer, Zirn, CDC 2008),
#: as tabulated to seven digits: +3 V, -3, +3, -3, +3 with these switches, and the motor
#: mass moving backwards between the two reversal times
PUBLISHED = {"switches": [0.0416854, 0.0525894, 0.0786491, 0.0878590], "tf": 0.0886180,
             "reversals": [0.04800526, 0.05635593]}


def test_the_motor_refined_is_the_published_solution():
    """The refined voltage has the published structure, its switch, reversal and final
    times a common 8 us (0.009 %) before the published ones; the published input itself
    misses the target on this model by 2e-4 L, the refined one meets it to round-off."""
    motor = motor_plant()
    friction = cf.Friction(2.1, 2.1, velocity="v1", input="Ff")
    target = np.array([0.01, 0, 0.01, 0, 0])
    res = cf.design_motion(motor, target, umax=3, friction=friction, num_samples=40,
                           motion="any", milp=False)
    ref = cf.refine(res)
    assert ref.success, ref.message
    assert ref.segment_inputs[0].tolist() == [3, -3, 3, -3, 3]
    ours = np.r_[ref.switch_times[0], ref.reversal_times, ref.tf]
    theirs = np.r_[PUBLISHED["switches"], PUBLISHED["reversals"], PUBLISHED["tf"]]
    offset = theirs - ours
    assert 0 < offset.mean() < 1e-5
    assert np.max(np.abs(offset - offset.mean())) < 5e-7
    assert ref.residual < 1e-9
    assert ref.stuck_intervals[0][0] == 0.0 and ref.stuck_intervals[0][1] < 2e-4
    published = cf.friction_response(motor, np.r_[0, PUBLISHED["switches"], PUBLISHED["tf"]],
                                     [3, -3, 3, -3, 3], friction)
    missed = np.abs(published.final_state - target)[[0, 2]] / 0.01  # x1, x2 against L
    assert 1e-4 < missed.max() < 5e-4
    assert ref.tf < res.tf


@settings(max_examples=2, deadline=None, derandomize=True,
          phases=[Phase.explicit, Phase.reuse, Phase.generate],
          suppress_health_check=[HealthCheck.too_slow])
@given(m1=st.floats(0.5, 2.0), m2=st.floats(0.5, 2.0), k=st.floats(2.0, 6.0),
       tau=st.floats(0.05, 0.3), fc=st.floats(0.05, 0.2))
def test_a_refined_lagged_actuator_reaches_in_the_tests_own_simulation(m1, m2, k, tau, fc):
    """The refined input of a random lagged actuator (any motion), given to the test's own
    event-driven simulation, ends at the target; its t_f lies within the sampling gap
    below the sampled design's."""
    sys = _lagged_plant(m1, m2, k, tau)
    fs = 1.5 * fc
    xf = np.array([1.0, 1.0, 0, 0, 0])
    res = cf.design_motion(sys, xf, umax=1, num_samples=24, tf_rtol=1e-6, motion="any",
                           milp=False, friction=cf.Friction(fs, fc, velocity="v2", input="Ff"))
    ref = res.refine()
    assert ref.success, ref.message
    final = _event_simulation(sys, ref.breakpoints, ref.segment_inputs[0], fc, fs)
    assert np.max(np.abs(final - xf) / res.manoeuvre.state_scale) < 1e-7
    assert res.tf - 8 * res.dt <= ref.tf <= res.tf * (1 + 1e-9)
    assert set(np.unique(ref.segment_inputs)) <= {-1.0, 1.0}


def test_the_refined_verification_fails_perturbed_durations():
    res = cf.design_motion(_sliding_mass(1.0), [1.0, 0.0], umax=1.0, num_samples=21,
                           friction=cf.Friction(0.4, 0.3, velocity="v", input="Ff"))
    ref = cf.refine(res)
    d = np.diff(ref.breakpoints)
    fields = dict(stopped="converged", method="newton", tf_minimized=True,
                  model_residual=0.0, iterations=0, seconds=0.0)
    assert _verified(res, ref.segment_inputs, d, fields).success
    bad = _verified(res, ref.segment_inputs, d * [1 + 1e-4, 1.0], fields)
    assert not bad.success and "stick-slip final state" in bad.message
    # braking for half as long again pushes the forward design's body backwards
    back = _verified(res, ref.segment_inputs, d * [1.0, 1.5], fields)
    assert not back.success and "reverses the body" in back.message
    assert back.reversal_times  # the simulation's reversal event
    # a final time above the sampled design's is no minimum of the structure ...
    assert "lies above the sampled" in _verified(res, ref.segment_inputs, d * 1.01,
                                                  fields).message
    # ... and one further below it than the sampling gap is no refinement of it
    longer = copy.copy(res)
    longer.tf = 2 * res.tf
    assert "more than the sampling gap" in _verified(longer, ref.segment_inputs, d,
                                                      fields).message


def test_the_structure_splits_a_switch_sample_by_its_impulse():
    res = cf.design_motion(cf.mass_spring_chain([1.0], []), [1.0, 0.0], umax=1,
                           num_samples=21)
    levels, d = motion_structure(res)
    assert levels.tolist() == [[1.0, -1.0]]
    assert d == pytest.approx([res.tf / 2, res.tf / 2], rel=1e-6)  # the middle sample split
    merged = _merged(np.array([[1.0, 1.0, -1.0]]), np.array([0.5, 0.5, 1.0]), 0.0)
    assert merged[0].tolist() == [[1.0, -1.0]] and merged[1].tolist() == [1.0, 1.0]


def test_refine_refuses_what_it_cannot_refine():
    res = cf.design_motion(cf.mass_spring_chain([1.0], []), [1.0, 0.0], umax=1, num_samples=20)
    with pytest.raises(cf.CtrlfricError, match="method='auto' or 'shooting'"):
        cf.refine(res, method="newton")
    out = cf.refine(res, max_seconds=1e-9)
    assert not out.success and out.stopped == "budget" and "budget" in out.message
    res.success = False
    out = cf.refine(res)
    assert not out.success and out.stopped == "refused"


def test_the_reversed_schedule_turns_the_mid_move_rests_against_the_run():
    """Where a forward solution's body rests on the velocity floor in mid-move (not at
    the start or the end), the candidate schedule moves it backwards there."""
    v = np.array([0, 0, 1, 2, 1e-9, 1e-9, 2, 1, 0])  # at the samples; held on each interval
    N = v.size - 1
    lp = SimpleNamespace(plant=SimpleNamespace(velocity_row=np.array([0.0, 1.0])),
                         floor=1e-9, m=SimpleNamespace(coulomb=1.0),
                         flows=lambda tf, N, mode: [(np.eye(2), np.zeros((2, 2)))] * 4)
    design = SimpleNamespace(schedule=MotionSchedule([0, 1, 1, 1, 1, 1, 1, 1]), tf=1.0,
                             solution=SimpleNamespace(states=np.vstack([np.zeros(N + 1), v]),
                                                      inputs=np.zeros((1, N))))
    assert reversed_schedule(lp, N, design).array().tolist() == [0, 1, 1, 1, -1, -1, 1, 1]
    moving = SimpleNamespace(schedule=design.schedule, tf=1.0, solution=SimpleNamespace(
        states=np.vstack([np.zeros(N + 1), v + 1.0]), inputs=np.zeros((1, N))))
    assert reversed_schedule(lp, N, moving) is None
