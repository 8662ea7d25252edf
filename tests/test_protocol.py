"""Every result keeps one protocol: success, message, summary(), to_dict(), plot(), HTML."""

import json

import numpy as np
import pytest
from control import ControlPlot

import ctrlfric as cf
from ctrlfric.io.protocol import Result


@pytest.fixture(scope="module")
def results():
    sys = cf.mass_spring_chain([1.0, 1.0], 1.0)
    design = cf.design_rest_to_rest(sys, [1, 1, 0, 0], umax=1, num_samples=60)
    ex = cf.paper.two_mass_example()
    return {
        "DesignResult": design,
        "RefinedDesign": design.refine(),
        "QuantizedInput": design.refine().quantize(1e-7),
        "SwitchingMap": cf.switching_map(ex.sys, ex.friction, ex.umax, [0.001, 0.1],
                                         num_samples=80, progress=False),
        "PulseComparison": cf.compare_pulse_designs(num_samples=120),
        "RobustTradeoff": cf.robust_tradeoff(sys, [1, 1, 0, 0], umax=1, tolerances=(0.05,),
                                             num_samples=60),
    }


@pytest.mark.parametrize("name", ["DesignResult", "RefinedDesign", "QuantizedInput",
                                  "SwitchingMap", "PulseComparison", "RobustTradeoff"])
def test_every_result_keeps_the_protocol(results, name):
    res = results[name]
    assert isinstance(res, Result) and isinstance(res, getattr(cf, name))
    assert isinstance(res.success, bool) and res.success  # these cases all verify
    assert isinstance(res.message, str) and res.message
    text = res.summary()
    assert text.splitlines()[0].startswith("ctrlfric") or "design" in text.splitlines()[0]
    assert str(res) == text
    data = res.to_dict()
    assert data["units"] and json.loads(json.dumps(data)) == data  # JSON as it is
    assert "<table" in res._repr_html_()
    assert isinstance(res.plot(), ControlPlot)


def test_a_study_reports_a_failed_design_as_its_own_failure(results):
    m = results["SwitchingMap"]
    broken = cf.SwitchingMap(distances=m.distances, tf=m.tf, switch_times=m.switch_times,
                             regions=m.regions, verified=np.array([True, False]),
                             lp_solves=m.lp_solves, design_seconds=m.design_seconds)
    assert not broken.success and "1 of 2" in broken.message
    assert broken.to_dict()["success"] is False


def test_refined_design_has_fixed_attributes_and_the_cli_json_is_its_to_dict(results):
    ref = results["RefinedDesign"]
    fields = {name: getattr(ref, name) for name in ref.FIELDS}
    with pytest.raises(TypeError, match="unknown"):
        cf.RefinedDesign(**fields, extra=1)
    with pytest.raises(TypeError, match="missing"):
        cf.RefinedDesign(success=True)
    data = ref.to_dict()
    # the floating oscillator's published time-optimal switch times (m1 = m2 = k = 1)
    assert data["tf"] == pytest.approx(4.2178665, abs=1e-6)
    assert data["switch_times"] == pytest.approx([1.0026784, 2.1089333, 3.2151881], abs=1e-6)


def test_segments_are_named_tuples():
    seq = cf.PulseSequence([0.0, 1.0, 3.0], [2.0, 0.0], ["bang", "off"])
    first, second = seq.segments()
    assert (first.start, first.end, first.kind) == (0.0, 1.0, "bang")
    assert second.kind == "off" and second.amplitudes.tolist() == [0.0]
