"""python-control's conventions: names, defaults by context, every plot at top level."""

import inspect
import warnings

import numpy as np
import pytest

import ctrlfric as cf


def test_set_defaults_sets_one_context_and_refuses_unknown_keys():
    try:
        cf.set_defaults("design", num_samples=123, tf_rtol=1e-6)
        assert cf.config.defaults["design.num_samples"] == 123
        assert cf.config.defaults["design.tf_rtol"] == 1e-6
        with pytest.raises(cf.CtrlfricError, match="did you mean 'design.num_samples'"):
            cf.set_defaults("design", num_sample=5)
        with pytest.raises(cf.CtrlfricError, match="unknown defaults context"):
            cf.set_defaults("desing", num_samples=5)
        # a misspelt key assigned directly is refused too, not silently added
        with pytest.raises(cf.CtrlfricError, match="unknown ctrlfric default"):
            cf.config.defaults["design.num_sample"] = 5
        assert "design.num_sample" not in cf.config.defaults
        # nothing of a refused call is set
        with pytest.raises(cf.CtrlfricError):
            cf.set_defaults("design", num_samples=77, num_sample=5)
        assert cf.config.defaults["design.num_samples"] == 123
    finally:
        cf.reset_defaults()
    assert cf.config.defaults["design.num_samples"] == 400


def test_every_plot_function_is_exported_at_top_level():
    plots = [n for n in cf.plots.__all__ if n.endswith("_plot")]
    assert plots and all(getattr(cf, n) is getattr(cf.plots, n) for n in plots)
    assert set(plots) <= set(cf.__all__)
    assert "residual_energy_plot" in cf.__all__


def test_friction_response_is_the_python_control_name_of_the_simulator():
    assert cf.simulate_friction is cf.friction_response
    sys = cf.mass_spring_chain([1.0], [])
    resp = cf.friction_response(sys, [0, 1, 3], [2.0, 0.0], cf.Friction(1.5, 1.0))
    assert resp.final_state[0] == pytest.approx(1.0, abs=1e-12)  # 0.5 + 0.5 m (by hand)


@pytest.mark.parametrize("call, new, old", [
    (lambda: cf.residual_energy(model=cf.MassSpringChain([1.0, 2.0], 4.0),
                                state=[0.1, 0, 0, 1], target=[0, 0, 0, 0]), "sys", "model"),
    (lambda: cf.rigid_body_pulse(0.001, 180.0, coulomb=111.0, umax=500.0), "friction",
     "coulomb"),
    (lambda: cf.rigid_body_pulse(0.001, 180.0, 111.0, force=500.0), "umax", "force"),
    (lambda: cf.augment_sensitivity(model=cf.MassSpringChain([80, 100], 1e5),
                                    parameters="k"), "sys", "model"),
])
def test_old_argument_names_work_with_a_deprecation_warning(call, new, old):
    with pytest.warns(DeprecationWarning, match=f"'{old}' is now called '{new}'"):
        call()


def test_renamed_arguments_give_the_same_answers_and_refuse_both_names():
    chain = cf.MassSpringChain([1.0, 2.0], 4.0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        old = cf.residual_energy(model=chain, state=[0.1, 0, 0, 1], target=[0, 0, 0, 0])
        pulse_old = cf.rigid_body_pulse(0.001, 180.0, coulomb=111.0, force=500.0)
    # 1/2 m2 v2^2 + 1/2 k x1^2, by hand
    assert old == pytest.approx(0.5 * 2.0 * 1.0 + 0.5 * 4.0 * 0.01)
    assert cf.residual_energy(chain, [0.1, 0, 0, 1], final_state=[0, 0, 0, 0]) == old
    pulse = cf.rigid_body_pulse(0.001, 180.0, cf.Friction(137.0, 111.0), umax=500.0)
    np.testing.assert_array_equal(pulse.breakpoints, pulse_old.breakpoints)
    with pytest.raises(TypeError, match="not both"):
        cf.residual_energy(chain, [0, 0, 0, 0], [0, 0, 0, 0], model=chain)
    with pytest.raises(TypeError, match="missing required argument 'final_state'"):
        cf.residual_energy(chain, [0, 0, 0, 0])


def test_public_functions_use_python_control_parameter_names():
    drift = {"model": "sys", "target": "final_state", "force": "umax"}
    for name in cf.__all__:
        obj = getattr(cf, name)
        if not inspect.isfunction(obj):
            continue
        for param in inspect.signature(obj).parameters.values():
            if param.name in drift and param.kind is not param.KEYWORD_ONLY:
                pytest.fail(f"{name}: {param.name!r} should be {drift[param.name]!r} "
                            "(the old name may stay as a keyword-only alias)")
