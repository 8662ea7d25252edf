"""Exact switch times: independent of N, bounded in time, never reported when wrong."""

import json

import control as ct
import numpy as np
import pytest
from scipy.linalg import expm

import ctrlfric as cf
from ctrlfric.cli import main


def _bang_bang_final(A, B, seq, bias=0.0):
    """Own propagation of a piecewise-constant input from rest (matrix exponentials)."""
    n = A.shape[0]
    M = np.zeros((n + 1, n + 1))
    M[:n, :n], M[:n, n] = A, B
    x = np.zeros(n)
    for dur, a in zip(seq.durations, seq.amplitudes, strict=True):
        E = expm(M * dur)
        x = E[:n, :n] @ x + E[:n, n] * (a - bias)
    return x


@pytest.fixture(scope="module")
def frictionless_reference():
    sys = cf.mass_spring_chain([80, 100], 1e5)
    res = cf.design_rest_to_rest(sys, cf.rigid_translation(sys, 0.01), umax=500,
                                 num_samples=400)
    return cf.refine(res)


@pytest.mark.parametrize("N", [100, 2000, 5000])
def test_frictionless_structure_and_switch_times_do_not_depend_on_N(frictionless_reference, N):
    sys = cf.mass_spring_chain([80, 100], 1e5)
    res = cf.design_rest_to_rest(sys, cf.rigid_translation(sys, 0.01), umax=500, num_samples=N)
    ref = cf.refine(res)
    assert ref.success and ref.method == "newton" and ref.stopped == "converged"
    assert len(ref.switch_times) == 3  # bang-bang with three switches (Figure 3 shape)
    np.testing.assert_allclose(ref.switch_times, frictionless_reference.switch_times, atol=1e-8)
    assert ref.tf == pytest.approx(frictionless_reference.tf, abs=1e-8)
    assert ref.tf <= res.tf
    # independent: the refined bang-bang input ends at rest at the target
    x = _bang_bang_final(np.asarray(sys.A), np.asarray(sys.B).ravel(), ref.pulses)
    np.testing.assert_allclose(x, [0.01, 0.01, 0, 0], atol=1e-10)


@pytest.mark.parametrize("N", [100, 400, 1600])
def test_desensitized_floating_oscillator_matches_the_published_time(N):
    # the robust (desensitized) time-optimal rest-to-rest input of the floating oscillator
    # (m1 = m2 = k = 1, |u| <= 1, d = 1) has t_f = 5.8659584 and five switches
    sys = cf.mass_spring_chain([1, 1], 1.0)
    res = cf.design_rest_to_rest(sys, [1, 1, 0, 0], umax=1, num_samples=N, desensitize="k")
    ref = cf.refine(res)
    assert ref.success and len(ref.switch_times) == 5
    assert ref.tf == pytest.approx(5.8659584, abs=1e-7)


def test_paper_desensitized_design_minimises_tf_with_kkt(two_mass):
    out = []
    for N in (400, 1600):
        res = cf.design_rest_to_rest(two_mass.sys, cf.rigid_translation(two_mass.sys, 0.1),
                                     umax=500, friction=two_mass.friction, num_samples=N,
                                     desensitize="k")
        ref = cf.refine(res)
        assert ref.success and ref.method == "minimum-time" and ref.tf_minimized
        assert ref.optimality < 1e-6  # first-order optimality of min t_f over the durations
        assert ref.tf < res.tf  # below the sampled minimum, by less than the sampling gap
        out.append(ref)
    np.testing.assert_allclose(out[0].switch_times, out[1].switch_times, atol=1e-8)
    # the least-norm root the issue reported sat at 0.4329663 (N = 400): the minimum is lower
    assert out[0].tf < 0.4329663 - 1e-7


def test_budget_stops_a_refinement(paper_designs):
    res = paper_designs[(0.01, False)]
    ref = cf.refine(res, max_seconds=1e-3)
    assert ref.stopped == "budget" and not ref.success
    assert "budget" in ref.message
    assert ref.design is res and res.success  # the verified sampled design stays available


def test_refine_of_a_failed_design_returns_at_once():
    sys = cf.mass_spring_chain([80, 100], 111111.1111)
    with cf.config.use(**{"verify.stiction_position_rtol": 1e-12}):
        with pytest.warns(cf.VerificationWarning):
            res = cf.design_rest_to_rest(sys, cf.rigid_translation(sys, 0.001), umax=500,
                                         friction=cf.Friction(137, 111), num_samples=100)
    ref = cf.refine(res)
    assert ref.stopped == "refused" and not ref.success and ref.seconds < 1.0


def test_desensitized_stiction_case_finishes_within_its_budget(two_mass):
    # issue 14: this refinement never finished (9 minutes and more)
    res = cf.design_rest_to_rest(two_mass.sys, cf.rigid_translation(two_mass.sys, 0.01),
                                 umax=500, friction=two_mass.friction, desensitize="k")
    ref = cf.refine(res, max_seconds=5)
    assert ref.stopped in ("converged", "budget", "iterations")
    if ref.success:
        sim = cf.simulate_friction(res.sys, ref.pulses.breakpoints, ref.pulses.amplitudes,
                                   res.friction, method="ivp")
        assert np.max(np.abs(sim.final_state[:2] - 0.01)) <= 1e-6 * 0.01


@pytest.mark.parametrize("d, positive, keep_tf", [(0.001, True, True), (0.001, False, False)])
def test_each_shooting_strategy_is_needed(paper_designs, d, positive, keep_tf):
    # keep_tf=True (t_f at most the LP's) solves most stiction designs; the bipolar 1 mm
    # design needs the free final time
    ref = cf.refine(paper_designs[(d, positive)])
    assert ref.success and ref.method == "shooting" and not ref.tf_minimized
    assert ref.strategy == {"keep_tf": keep_tf}
    sim = cf.simulate_friction(ref.design.sys, ref.pulses.breakpoints, ref.pulses.amplitudes,
                               ref.design.friction, method="ivp")
    assert np.max(np.abs(sim.final_state[:2] - d)) <= 1e-6 * d


def test_wrong_numbers_are_never_printed_as_exact(capsys):
    args = ["design", "--masses", "80", "100", "--springs", "111111.1111", "--static", "137",
            "--coulomb", "111", "--umax", "500", "--distance", "0.01", "--samples", "400"]
    assert main(args + ["--refine-seconds", "0.001"]) == 0  # the design is verified
    text = capsys.readouterr().out
    assert "refinement failed: stopped by its budget" in text and "exact t_f" not in text
    assert main(args + ["--refine-seconds", "0.001", "--json"]) == 0
    refined = json.loads(capsys.readouterr().out)["refined"]
    assert refined["success"] is False and refined["tf"] is None
    assert refined["seconds"] >= 0 and "budget" in refined["reason"]
    assert main(args + ["--no-refine", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["refined"] is None


@pytest.mark.parametrize("N", [200, 800])
def test_cushioned_oscillation_refines_to_pontryagins_half_periods(N):
    """One 5 kg mass on a 10 N/m spring, from x = 2 m, v = 5 m/s to rest at the origin,
    |u| <= 5 N: Pontryagin's minimum principle gives u = -5 sign(sin(w t + phi)), so every
    interior arc lasts half a period pi / w; the refinement at N = 200 (once stopped by
    its 5 s budget) finds the same switch times as at N = 800, and the exact rotation
    about each arc's equilibrium u / k (written here) ends at rest at the origin."""
    m, k, umax = 5.0, 10.0, 5.0
    w = np.sqrt(k / m)
    sys = ct.ss([[0, 1], [-k / m, 0]], [[0], [1 / m]], np.eye(2), 0)
    res = cf.design_rest_to_rest(sys, [0.0, 0.0], [2.0, 5.0], umax=umax, num_samples=N)
    refined = res.refine()
    assert refined.success
    edges = np.r_[0.0, refined.switch_times, refined.tf]
    arcs = np.diff(edges)
    # the arcs follow the LP design the refinement starts from to about 2e-8 (1e-10 to
    # 1.7e-8 seen at N = 200, 1e-9 at 800) while t_f agrees to 1e-14
    assert np.allclose(arcs[1:-1], np.pi / w, rtol=0, atol=5e-8)
    assert np.all(arcs[[0, -1]] < np.pi / w)
    assert np.allclose(np.abs(refined.pulses.amplitudes), umax)
    x, v = 2.0, 5.0
    for width, u in zip(arcs, refined.pulses.amplitudes, strict=True):
        dx = x - u / k
        x = u / k + dx * np.cos(w * width) + v / w * np.sin(w * width)
        v = -w * dx * np.sin(w * width) + v * np.cos(w * width)
    assert abs(x) < 1e-9 and abs(v) < 1e-9
    assert refined.tf == pytest.approx(8.991770458325, abs=1e-9)  # both N: the same time
