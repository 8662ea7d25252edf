"""The equivalent input of Eq. (15) and the stuck-interval masks (ctrlfric.model.equivalent)."""

import numpy as np
import pytest

import ctrlfric as cf

FS, FC = 137.0, 111.0
FRICTION = cf.Friction(FS, FC)


def test_each_branch_of_eq15():
    u = np.array([500.0, 200.0, 300.0, 150.0, -400.0])
    stuck = np.array([False, True, True, True, False])
    out = cf.equivalent_control(u, stuck, FRICTION)
    # sliding: kept; stuck: Coulomb removed, and switched off inside the stiction band
    expected = [500.0, 0.0, 300.0 - FC, 0.0, -400.0]  # 200 - 111 = 89 < 137; 189 > 137
    np.testing.assert_array_equal(out, expected)
    np.testing.assert_array_equal(u, [500.0, 200.0, 300.0, 150.0, -400.0])  # not modified


def test_switch_off_only_with_a_holding_margin():
    u = np.array([200.0, 200.0])
    stuck = np.array([True, True])
    # spring force at the samples: far inside the band, then close to f_s at one end
    spring = np.array([10.0, 20.0, FS * (1 - 1e-4)])
    out = cf.equivalent_control(u, stuck, FRICTION, spring_force=spring, hold_margin=1e-3)
    np.testing.assert_allclose(out, [0.0, 200.0 - FC])
    looser = cf.equivalent_control(u, stuck, FRICTION, spring_force=spring, hold_margin=1e-5)
    np.testing.assert_allclose(looser, [0.0, 0.0])


def test_arrival_inputs_in_the_band_are_switched_off():
    u = np.array([120.0, 400.0])
    arriving = np.array([True, True])
    out = cf.equivalent_control(u, np.array([False, False]), FRICTION, arriving=arriving)
    np.testing.assert_array_equal(out, [0.0, 400.0])  # |120 - 111| < 137; |400 - 111| > 137


def test_keep_holding_keeps_the_lp_input_where_it_holds_the_body():
    u = np.array([500.0, 100.0, 100.0, 300.0, 120.0])
    stuck = np.array([False, True, True, True, False])
    arriving = np.array([False, False, False, False, True])
    spring = np.array([0.0, -90.0, -90.0, 40.0, -90.0, 0.0])
    out = cf.equivalent_control(u, stuck, FRICTION, arriving=arriving, spring_force=spring,
                                keep_holding=True)
    # |100 - 90| = 10 holds; |100 + 40| = 140 > 137 at one end: Eq. (15), switched off
    # (|100 - 111| < 137 and |spring| in the band); |300 + 40| holds neither: 300 - 111;
    # the arrival input is kept
    np.testing.assert_allclose(out, [500.0, 100.0, 0.0, 300.0 - FC, 120.0])
    # between the samples the spring force reaches -250 on the second interval
    low = np.array([0.0, -250.0, -90.0, -90.0, -90.0])
    high = np.array([0.0, -90.0, 40.0, 40.0, 0.0])
    ranged = cf.equivalent_control(u, stuck, FRICTION, spring_force=spring, keep_holding=True,
                                   spring_range=(low, high))
    assert ranged[1] == 0.0  # |100 - 250| = 150 > 137: not held by the LP input
    with pytest.raises(cf.CtrlfricError, match="spring_force"):
        cf.equivalent_control(u, stuck, FRICTION, keep_holding=True)


@pytest.mark.parametrize("velocity, stuck, arriving", [
    ([0.0, 1.0, 1.0], [False, False], [False, False]),
    ([0.0, 1.0, 0.0, 0.0, 1.0], [False, False, True, False], [False, True, False, False]),
    ([1e-6, 1e-6 + 5e-10, 1.0], [True, False], [False, False]),
])
def test_stuck_intervals(velocity, stuck, arriving):
    s, a = cf.stuck_intervals(np.array(velocity), 1e-6, 1e-9)
    assert s.tolist() == stuck and a.tolist() == arriving


def test_the_old_static_and_coulomb_arguments_still_work_with_a_deprecation_warning():
    u, stuck = np.array([500.0, 200.0, 300.0]), np.array([False, True, True])
    with pytest.warns(DeprecationWarning, match="friction=cf.Friction"):
        old = cf.equivalent_control(u, stuck, FS, FC)
    with pytest.warns(DeprecationWarning):
        keywords = cf.equivalent_control(u, stuck, static=FS, coulomb=FC)
    np.testing.assert_array_equal(old, cf.equivalent_control(u, stuck, FRICTION))
    np.testing.assert_array_equal(keywords, old)
    with pytest.raises(TypeError, match="not both"):
        cf.equivalent_control(u, stuck, FRICTION, FC)
    with pytest.raises(TypeError, match="needs friction"):
        cf.equivalent_control(u, stuck)
