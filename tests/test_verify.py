"""The acceptance check fails when it must: perturbed inputs, tightened thresholds."""

import warnings

import numpy as np
import pytest

import ctrlfric as cf
from ctrlfric.cli import main
from ctrlfric.plant import frictional_plant
from ctrlfric.verify import backward_travel, intersample_velocity, propagate_zoh, verify_input


def _check(res, raw, eq):
    return verify_input(res.manoeuvre, res.time, raw, eq, stuck=res.stuck)


def test_design_passes_its_own_check(paper_designs):
    res = paper_designs[(0.1, False)]
    v = _check(res, res.inputs, res.inputs_equivalent)
    assert v.passed and not v.failures
    assert v.nonlinear_position_error <= 1e-6 and v.residual_energy_ratio <= 1e-10


@pytest.mark.parametrize("scale", [1 + 1e-4, 1 - 1e-4])
def test_perturbed_input_fails(paper_designs, scale):
    res = paper_designs[(0.1, False)]
    v = _check(res, res.inputs * scale, res.inputs_equivalent * scale)
    assert not v.passed
    assert any("linear final-state error" in f for f in v.failures)
    assert any("nonlinear position error" in f for f in v.failures)


def test_one_sample_off_fails(paper_designs):
    res = paper_designs[(0.001, True)]
    raw, eq = res.inputs.copy(), res.inputs_equivalent.copy()
    k = int(np.argmax(eq))  # drop one full-force sample of the first pulse
    raw[k] = eq[k] = 0.0
    v = _check(res, raw, eq)
    assert not v.passed and v.nonlinear_position_error > 1e-3
    assert any("residual energy ratio" in f for f in v.failures)


def test_backward_sliding_between_samples_fails():
    # a single body pushed by a square wave: positive at the samples (every other
    # sample is a velocity peak), negative in between
    sys = cf.mass_spring_chain([1.0], [])
    plant = frictional_plant(sys)
    t = np.linspace(0, 1, 5)
    u = np.array([3.0, -1.0, 3.0, -1.0])
    x = propagate_zoh(plant, t, u, [0, 0], bias=1.0)
    V = intersample_velocity(plant, t, u, x, bias=1.0)
    assert V.shape == (15, 4)
    # exact: v(tau) on interval 1 is v_1 - 2 tau (u - f_c = -2)
    np.testing.assert_allclose(V[:, 1], x[1, 1] - 2 * 0.25 * np.arange(1, 16) / 16, atol=1e-12)
    assert backward_travel([0, 1, 2], [1.0, -1.0, -1.0], 2.0) == 0.5


def test_tightened_threshold_warns_and_fails():
    sys = cf.mass_spring_chain([80, 100], 111111.1111)
    with cf.config.use(**{"verify.stiction_position_rtol": 1e-12}):
        with pytest.warns(cf.VerificationWarning, match="nonlinear position error"):
            res = cf.design_rest_to_rest(sys, cf.rigid_translation(sys, 0.001), umax=500,
                                         friction=cf.Friction(137, 111), num_samples=100)
    assert not res.success and "nonlinear position error" in res.message
    assert res.verification.thresholds["position_rtol"] == 1e-12


def test_cli_exit_code_3_when_verification_fails(capsys):
    args = ["design", "--masses", "80", "100", "--springs", "111111.1111", "--static", "137",
            "--coulomb", "111", "--umax", "500", "--distance", "0.001", "--samples", "100"]
    with cf.config.use(**{"verify.stiction_position_rtol": 1e-12}):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            assert main(args) == 3
    assert main(args) == 0
    capsys.readouterr()


def test_thresholds_are_stated_in_config():
    d = cf.config.defaults
    assert d["verify.position_rtol"] == 1e-6 and d["verify.linear_rtol"] == 1e-6
    assert d["verify.stiction_position_rtol"] == 1e-3 and d["verify.backward_rtol"] == 1e-9


def test_velocity_between_samples_check_fails_where_the_body_would_reverse(paper_designs):
    # the 1 mm design holds the body on many intervals, where the LP's creeping body dips
    # slightly below zero between samples (the nonlinear body is held still there).
    # Judged as if the body slid everywhere (no stuck mask), the check must fire.
    res = paper_designs[(0.001, False)]
    held = _check(res, res.inputs, res.inputs_equivalent)
    assert held.passed
    slid = verify_input(res.manoeuvre, res.time, res.inputs, res.inputs_equivalent,
                        stuck=None)
    assert slid.min_intersample_velocity < -1e-8
    assert any("negative velocity between samples" in f for f in slid.failures)
