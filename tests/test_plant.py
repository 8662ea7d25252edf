"""The plant analysis (ctrlfric.model.plant) and the manoeuvre (ctrlfric.model.manoeuvre)."""

import control as ct
import numpy as np
import pytest
from oracles import Case, chain_matrices

import ctrlfric as cf
from ctrlfric.model.plant import chain_from_statespace, frictional_plant


def _case(masses, springs, actuated=0, dampers=None):
    return Case(masses=masses, springs=springs, dampers=dampers or [0.0] * len(springs),
                actuated=actuated, distance=0.0, umax=0.0, static=0.0, coulomb=0.0,
                positive=False, desensitize=None, num_samples=2)


def test_plant_recovers_mass_and_stiffness():
    chain = cf.MassSpringChain([1, 2, 3], [10, 20], actuated=2)
    plant = cf.plant.frictional_plant(chain.statespace())
    np.testing.assert_allclose(plant.M, chain.M)
    np.testing.assert_allclose(plant.K, chain.K)
    assert plant.velocity_index == 5 and plant.position_index == 2



def test_a_statespace_built_by_hand_is_read_as_a_chain():
    case = _case([1.5, 4.0, 2.0], [300.0, 50.0], actuated=1, dampers=[0.5, 0.0])
    A, B = chain_matrices(case)
    sys = ct.ss(A, B[:, None], np.eye(6)[:3], np.zeros((3, 1)))
    plant = frictional_plant(sys)
    assert plant.velocity_index == 4 and plant.position_index == 1
    np.testing.assert_allclose(np.diag(plant.M), case.masses)
    assert plant.total_mass == pytest.approx(7.5)
    x = np.array([0.1, 0.0, -0.2, 0.3, 0.0, 0.0])
    # force on mass 2: springs k1 (x1 - x2) + k2 (x3 - x2), damper c1 (v1 - v2), input
    assert plant.applied_force(x, 1.0) == pytest.approx(300 * 0.1 + 50 * -0.2 + 0.5 * 0.3
                                                        + 1.0)
    K = np.array([[300, -300, 0], [-300, 350, -50], [0, -50, 50]], float)
    v = x[3:]
    assert plant.energy(x, np.zeros(6)) == pytest.approx(
        0.5 * v @ np.diag(case.masses) @ v + 0.5 * x[:3] @ K @ x[:3])
    chain = chain_from_statespace(sys)
    np.testing.assert_allclose(chain.springs, [300.0, 50.0])
    np.testing.assert_allclose(chain.dampers, [0.5, 0.0])
    assert chain.actuated == 1


def test_a_plant_that_is_not_a_chain_is_refused_by_name():
    sys = ct.ss([[0, 1], [-1, -1]], [[0], [1]], [[1, 0]], [[0]])
    sys2 = ct.ss([[0, 1], [0, 0]], [[0], [1]], [[1, 0]], [[0]])  # one free mass
    assert chain_from_statespace(sys2).masses.tolist() == [1.0]
    with pytest.raises(cf.ModelError, match="spring-mass chain"):
        chain_from_statespace(ct.ss([[-1.0]], [[1.0]], [[1.0]], [[0.0]]))
    assert frictional_plant(sys).M is not None  # a grounded oscillator still has M and K
    with pytest.raises(cf.ModelError, match="floating spring-mass chain"):
        chain_from_statespace(sys)


def test_manoeuvre_mirrors_a_negative_move():
    sys = cf.mass_spring_chain([80, 100], 1e5)
    m = cf.Manoeuvre(sys, cf.rigid_translation(sys, -0.02), umax=500, umin=-300,
                     friction=cf.Friction(137, 111))
    assert m.direction == -1.0 and m.length == pytest.approx(0.02)
    assert (m.lower, m.upper) == (-500.0, 300.0)  # the mirrored problem's bounds
    assert (m.umin, m.umax) == (-300.0, 500.0) and m.input_span == 500.0
    np.testing.assert_array_equal(m.mirror(m.final_state), [0.02, 0.02, 0, 0])
    # positive pulses of a negative move push in the negative direction
    p = cf.Manoeuvre(sys, cf.rigid_translation(sys, -0.02), umax=500, positive=True,
                     friction=cf.Friction(137, 111))
    assert (p.lower, p.upper) == (0.0, 500.0) and (p.umin, p.umax) == (-500.0, 0.0)


def test_manoeuvre_time_scale_is_the_rigid_body_time_or_half_the_slowest_period():
    sys = cf.mass_spring_chain([80, 100], 1e5)
    fc, u = 111.0, 500.0
    m = cf.Manoeuvre(sys, cf.rigid_translation(sys, 0.1), umax=u, friction=cf.Friction(137, fc))
    # bang-bang with friction: accelerate at (u - fc) / M, brake at (u + fc) / M
    rigid = np.sqrt(2 * 0.1 * 180 * (1 / (u - fc) + 1 / (u + fc)))
    assert m.time_scale == pytest.approx(rigid, rel=1e-12)
    small = cf.Manoeuvre(sys, cf.rigid_translation(sys, 1e-7), umax=u)
    w = np.sqrt(1e5 * (1 / 80 + 1 / 100))  # the one vibration mode of the two masses
    assert small.time_scale == pytest.approx(0.5 * 2 * np.pi / w, rel=1e-9)


def test_manoeuvre_scales_and_checks():
    sys = cf.mass_spring_chain([1.0, 1.0], 1.0)
    m = cf.Manoeuvre(sys, [2, 2, 0, 0], umax=1)
    np.testing.assert_array_equal(m.state_scale(4.0), [2, 2, 0.5, 0.5])
    assert m.scaled_error([2, 2.002, 0, -0.001], 4.0) == pytest.approx(0.002)
    assert m.position_error([2, 2.002, 0, -0.001], 4.0) == pytest.approx(0.001)
    # body 1 moves at -1 for 1 s, then at +1: it slides back by 1 m, half of L
    assert m.backward_travel([0.0, 1.0, 2.0], [[0, 0, 0], [0, 0, 0], [-1, -1, 1],
                                               [0, 0, 0]]) == pytest.approx(0.5)
    assert m.bounds_violation([0.5, 1.2], [-1.1]) == pytest.approx(0.2)
    assert m.energy_reference(4.0) == pytest.approx(0.5 * 2 * 0.25)


@pytest.mark.parametrize("kw, match", [
    (dict(final_state=[1, 1, 0, 0], umax=1, umin=2), "smaller than umax"),
    (dict(final_state=[1, 1, 0, 0], umax=1, umin=0.5, friction=cf.Friction(0.2, 0.1)),
     "use umin <= 0"),
    (dict(final_state=[0, 0, 0, 0], umax=1), "must differ"),
    (dict(final_state=[0, 1, 0, 0], umax=1, friction=cf.Friction(0.2, 0.1)), "must move"),
    (dict(final_state=[1, 1, 0, 0], umax=0.1, friction=cf.Friction(0.2, 0.1)), "raise umax"),
    (dict(final_state=[1, 1, 0, 0]), "give umax"),
    (dict(final_state=[1, 1, 0], umax=1), "4 entries"),
])
def test_manoeuvre_refuses_bad_problems(kw, match):
    with pytest.raises(cf.CtrlfricError, match=match):
        cf.Manoeuvre(cf.mass_spring_chain([1.0, 1.0], 1.0), **kw)
