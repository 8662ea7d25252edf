"""The engine's structure: a frozen problem, one budget, one policy, typed outcomes."""

from dataclasses import replace
from types import SimpleNamespace

import numpy as np
import pytest

import ctrlfric as cf
import ctrlfric._lp.backends.clarabel as clarabel
import ctrlfric._lp.sampled as sampled
from ctrlfric._lp.budget import Budget, OutOfSolves, OutOfTime
from ctrlfric._lp.outcome import FAILED, INFEASIBLE, SolveOutcome
from ctrlfric._lp.policy import SolvePolicy
from ctrlfric._lp.rows import sample_rows
from ctrlfric._lp.sampled import RestToRestLP
from ctrlfric._lp.search import _Bracket, _newton_estimate, _Point, minimum_time


def _oscillator_lp(solver="clarabel", **kw):
    plant = cf.plant.frictional_plant(cf.mass_spring_chain([1, 1], 1.0))
    return RestToRestLP(plant, [0, 0, 0, 0], [1, 1, 0, 0], -1, 1, time_scale=2.0,
                        velocity_epsilon=1e-6, breakaway_margin=1e-6, solver=solver, **kw)


def test_the_sampled_problem_is_frozen():
    lp = _oscillator_lp()
    with pytest.raises(AttributeError, match="SampledProblem"):
        lp.x0 = np.zeros(4)
    with pytest.raises(ValueError, match="read-only"):
        lp.state_scale[0] = 1.0
    with pytest.raises(ValueError, match="read-only"):
        lp.problem.xf[0] = 2.0
    assert lp.xf.tolist() == [1.0, 1.0, 0.0, 0.0]  # unchanged
    lp.inline_bound_cuts = (200, 1e-3)  # the solver's state may change
    with pytest.raises(AttributeError):
        lp.no_such_thing  # noqa: B018


def test_one_budget_counts_every_lp_and_names_the_real_total():
    lp = _oscillator_lp()
    budget = Budget(4, None)
    with pytest.raises(OutOfSolves, match="budget of 4 LPs"):
        minimum_time(lp, 200, 2.0, budget=budget)
    assert budget.used == 4
    # a refusal of the design names the design's own budget, not what was left of it
    with pytest.raises(cf.InfeasibleError, match="budget of 3 LPs"):
        cf.design_rest_to_rest(cf.mass_spring_chain([1, 1], 1.0), [1, 1, 0, 0], umax=1,
                               num_samples=200, max_lp_solves=3)


def test_running_out_of_time_passes_through_the_coarse_grids():
    # the coarse grid's failures are skipped (they say nothing of the fine grid), but the
    # time limit is the search's answer, recognised by its type, not by its text
    lp = _oscillator_lp()
    with pytest.raises(OutOfTime, match="time limit"):
        minimum_time(lp, 400, 2.0, budget=Budget(None, 0.0, start=0.0))


def test_a_banded_interior_point_lp_stops_at_its_time_limit(monkeypatch):
    # Clarabel takes the call's time limit (a 50-mass chain's banded LP ran 16 s past a
    # 20 s budget): with no time left it stops at once and says it failed, and the same
    # kept solver solves the LP again once it has time (started whatever its setup costs)
    monkeypatch.setattr(clarabel, "SETUP_PER_BUILD", None)
    lp = _oscillator_lp()
    out = clarabel.solve(lp, 4.3, 200, exact=True, time_limit=0.0)
    assert out.status == FAILED and "MaxTime" in out.message
    again = clarabel.solve(lp, 4.3, 200, exact=True, time_limit=60.0)
    assert again.solved


def test_a_failed_lp_falls_back_to_highs_and_spends_two_lps(monkeypatch):
    calls = []

    def failing(lp, tf, N, **kw):
        calls.append(tf)
        return SolveOutcome(FAILED, tf, message="forced failure", backend="clarabel")

    monkeypatch.setattr(clarabel, "solve", failing)
    monkeypatch.setitem(cf._lp.backends.BANDED, "clarabel", clarabel)
    lp = _oscillator_lp()
    policy = SolvePolicy(lp, Budget(10, None))
    out = policy.exact(4.3, 200)
    assert calls == [4.3] and out.solved and out.backend == "highs"
    assert policy.budget.used == 2
    # below the minimum time the exact LP's miss is evidence (a slack), not a failure
    miss = policy.exact(4.0, 200)
    assert miss.status == INFEASIBLE and miss.evidence and miss.slack > 0


def test_both_forms_take_the_sample_rows_from_one_catalogue():
    plant = cf.plant.frictional_plant(cf.mass_spring_chain([1.0, 1.0], 1.0))
    kw = dict(coulomb=0.1, static=0.2, time_scale=4.0, velocity_epsilon=1e-6,
              breakaway_margin=1e-6, state_bounds=[([-1, 1, 0, 0], -0.3, 0.3)])
    banded = RestToRestLP(plant, [0] * 4, [1, 1, 0, 0], -1, 1, solver="clarabel", **kw)
    auto = RestToRestLP(plant, [0] * 4, [1, 1, 0, 0], -1, 1, solver="auto", **kw)
    rows = sample_rows(banded)
    assert [r.key for r in rows] == [-1, 0] == auto.condensed_form.sample_kinds()
    a, b = auto.solve(6.0, 120, exact=True), banded.solve(6.0, 120, exact=True)
    # each answer meets the catalogue's rows at every sample, propagated here
    for sol, lp in ((a, auto), (b, banded)):
        z = sol.states / lp.state_scale[:, None]
        for row in rows:
            values = row.coef @ z[:, 1:-1]
            assert values.min() >= row.lower - 1e-7 and values.max() <= row.upper + 1e-7


def _issue_chain(n, friction):
    """A chain of issue 25's kind (seed 1) and its 1 cm rigid translation."""
    rng = np.random.default_rng(1)
    sys = cf.mass_spring_chain(rng.uniform(0.5, 2.0, n), rng.uniform(2e3, 2e4, n - 1))
    return sys, cf.rigid_translation(sys, 0.01), cf.Friction(8, 6) if friction else None


def test_a_slack_penalty_too_weak_for_the_plant_is_raised(monkeypatch):
    # phi = alpha - rho sigma says nothing of the minimum time where a unit of slack buys
    # more than rho in alpha (a 50-mass chain at rho = 1e3 reached 14.5 times its target
    # with sigma = 0.014, missing its intersample cuts).  Started at rho = 1 here, the
    # design raises it and finds the minimum time of the default, in about as many LPs;
    # without the raise the reach values mislead the search into the exact-LP fallback
    sys, xf, friction = _issue_chain(5, True)
    kw = dict(umax=50.0, friction=friction, num_samples=100)
    ref = cf.design_rest_to_rest(sys, xf, **kw)
    raised = []
    stiffen = RestToRestLP.stiffen_penalty

    def recording(lp, sol):
        rho = lp.elastic_penalty
        if not stiffen(lp, sol):
            return False
        raised.append((rho, sol))
        return True

    monkeypatch.setattr(RestToRestLP, "stiffen_penalty", recording)
    monkeypatch.setattr(RestToRestLP, "elastic_penalty", 1.0)
    res = cf.design_rest_to_rest(sys, xf, **kw)
    assert raised and all(s.alpha > 1 and rho * s.sigma >= sampled.SLACK_SHARE
                          for rho, s in raised)
    assert res.success and res.tf_certified
    assert abs(res.tf - ref.tf) <= 1e-7 * ref.tf
    assert res.lp_solves <= ref.lp_solves + 3
    monkeypatch.setattr(RestToRestLP, "stiffen_penalty", lambda lp, sol: False)
    weak = cf.design_rest_to_rest(sys, xf, **kw)
    assert weak.lp_solves > 2 * ref.lp_solves


def test_the_penalty_rises_by_its_growth_up_to_its_cap():
    lp = _oscillator_lp()
    sol = lp.solve(6.0, 100, derivative=True)  # past the minimum time: no slack
    assert sol.alpha > 1 and sol.sigma <= sampled.EXACT_TOLERANCE
    assert not lp.stiffen_penalty(sol) and lp.elastic_penalty == sampled.ELASTIC_PENALTY
    bought = replace(sol, alpha=5.0, sigma=1e-2)  # reach bought with slack
    short = replace(sol, alpha=0.5, sigma=1e-2)   # short of the target: the penalty holds
    cheap = replace(sol, alpha=1.4, sigma=5e-6)   # rho sigma = 5e-3: a little slack
    assert not lp.stiffen_penalty(short) and not lp.stiffen_penalty(cheap)
    seen = []
    while lp.stiffen_penalty(bought):
        seen.append(lp.elastic_penalty)
    assert seen == [1e4, 1e5, 1e6] and sampled.MAX_ELASTIC_PENALTY == 1e6
    assert _oscillator_lp().elastic_penalty == sampled.ELASTIC_PENALTY  # per LP


def test_a_negative_reach_value_steps_by_newton_on_phi():
    # after cut rows entered at the minimum of a 50-mass chain phi fell to -0.66 there, and
    # the search doubled t_f (ten LPs to come back); with phi's slope it steps by Newton
    def point(tf, phi, dphi):
        return _Point.of(tf, SimpleNamespace(phi=phi, dphi_dtf=dphi))
    p = point(1.7, -0.66, 40.0)
    assert _newton_estimate(p, _Bracket(), None) == pytest.approx(1.7 + 1.66 / 40.0)
    assert _newton_estimate(point(1.7, -0.66, None), _Bracket(), None) == 3.4  # no slope
    assert _newton_estimate(point(1.7, -0.66, 0.1), _Bracket(), None) == 3.4  # capped at 2x


def test_clarabel_is_not_started_where_its_setup_would_outlast_the_time_left():
    # Clarabel's time limit stops neither its setup nor its first iteration: a solve begun
    # 9 s before a 60 s limit (a 50-mass chain at N = 1600) ended 28 s past it.  Where
    # they would outlast what is left (their estimate: SETUP_PER_BUILD times the seconds
    # the LP took to build), the solver is not started and the failure says why
    lp = _oscillator_lp("clarabel")
    with pytest.raises(cf.SolverError, match="not started.*outlast the time limit"):
        lp.solve(6.0, 400, exact=True, time_limit=1e-9)
    sol = lp.solve(6.0, 400, exact=True, time_limit=60.0)
    assert sol.backend == "clarabel" and sol.phi == 1.0
