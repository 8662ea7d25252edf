"""ctrlfric.plots: every plot returns a ControlPlot whose lines hold the result's data."""

import control as ct
import matplotlib.pyplot as plt
import numpy as np
import pytest

import ctrlfric as cf
from ctrlfric.plots import design_plot, pulse_sequence_plot, refined_plot


@pytest.fixture(scope="module")
def design():
    return cf.design_rest_to_rest(cf.mass_spring_chain([1, 1], 1.0), [1, 1, 0, 0], umax=1,
                                  num_samples=50)


def test_design_plot_draws_the_inputs_and_states(design):
    cplt = design.plot()
    assert isinstance(cplt, ct.ControlPlot) and cplt.axes.shape == (3, 1)
    raw, equivalent = cplt.lines[0, 0]
    np.testing.assert_array_equal(raw.get_xdata(), design.time)
    np.testing.assert_array_equal(raw.get_ydata()[:-1], design.inputs)  # held, last repeated
    assert raw.get_ydata()[-1] == design.inputs[-1]
    np.testing.assert_array_equal(equivalent.get_ydata()[:-1], design.inputs_equivalent)
    x1, x2, sim1, sim2 = cplt.lines[1, 0]  # LP displacements, then the simulated ones
    np.testing.assert_array_equal(x2.get_ydata(), design.states[1])
    np.testing.assert_array_equal(sim1.get_ydata(), design.nonlinear_response.states[0])
    assert sim1.get_linestyle() == "--"
    v1 = cplt.lines[2, 0][0]
    np.testing.assert_array_equal(v1.get_ydata(), design.states[2])
    assert [a.get_ylabel() for a in cplt.axes[:, 0]] == [
        "input u (N)", "displacement (m)", "velocity (m/s)"]


def test_design_plot_on_given_axes_and_without_simulation(design):
    fig, axes = plt.subplots(3, 1)
    cplt = design_plot(design, ax=axes, nonlinear=False)
    assert cplt.figure is fig and cplt.axes[1, 0] is axes[1]
    assert len(cplt.lines[1, 0]) == 2  # no dashed simulation
    with pytest.raises(cf.CtrlfricError, match="3 x 1 axes"):
        design_plot(design, ax=axes[0])


def test_pulse_sequence_and_refined_plots(design):
    seq = cf.PulseSequence([0.0, 1.0, 3.0], [2.0, -1.0])
    line = pulse_sequence_plot(seq, color="C3").lines[0, 0][0]
    np.testing.assert_array_equal(line.get_xdata(), [0.0, 1.0, 3.0])
    np.testing.assert_array_equal(line.get_ydata(), [2.0, -1.0, -1.0])
    ref = design.refine()
    sampled, refined = refined_plot(ref).lines[0, 0]
    np.testing.assert_array_equal(sampled.get_xdata(), design.time)
    np.testing.assert_array_equal(refined.get_xdata(), ref.pulses.breakpoints)
    assert "refined" in refined.get_label()
    assert ref.plot().lines[0, 0][1].get_label() == refined.get_label()


def test_residual_energy_plot_draws_the_sweep(design):
    factors = [0.9, 1.0, 1.1]
    line = cf.residual_energy_plot([design], "k", factors, labels=["mine"]).lines[0, 0][0]
    f, e = cf.residual_energy_sweep(design, "k", factors)
    np.testing.assert_allclose(line.get_xdata(), 100 * (f - 1))
    np.testing.assert_allclose(line.get_ydata(), np.maximum(e, 1e-300))
    assert line.get_label() == "mine"


def test_response_names_the_system(design):
    resp = design.response()
    assert resp.sysname.endswith("(LP design)")
    # python-control's own plot of it works and labels the traces
    cplt = resp.plot()
    assert isinstance(cplt, ct.ControlPlot)
