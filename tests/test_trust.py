"""Cases from the reliability issue: false successes, false refusals, crashes.

Every expected value here comes from outside the code under test: the minimum
times are those of an independent dense LP (HiGHS) reported in the issue, and
each design is checked with an own ZOH propagation and the solve_ivp simulator.
"""

import numpy as np
import pytest
from oracles import Case, check_success
from scipy.linalg import expm

import ctrlfric as cf


def _zoh_final(sys, t, u, bias, x0=None):
    A, B = np.asarray(sys.A), np.asarray(sys.B).ravel()
    n = A.shape[0]
    M = np.zeros((n + 1, n + 1))
    M[:n, :n], M[:n, n] = A, B
    x = np.zeros(n) if x0 is None else np.asarray(x0, float)
    for k, dt in enumerate(np.diff(t)):
        E = expm(M * dt)
        x = E[:n, :n] @ x + E[:n, n] * (u[k] - bias)
    return x


def _independently_verified(res, d, positive_friction=True):
    target = cf.rigid_translation(res.sys, d)
    bias = res.friction.coulomb * np.sign(d) if res.friction else 0.0
    n = len(target) // 2
    xf = _zoh_final(res.sys, res.time, res.inputs, bias)
    assert np.max(np.abs(xf[:n] - target[:n])) <= 1e-6 * abs(d)
    sim = cf.simulate_friction(res.sys, res.time, res.inputs_equivalent, res.friction,
                               method="ivp")
    tol = 1e-3 if res.stuck.any() else 1e-6
    assert np.max(np.abs(sim.final_state[:n] - target[:n])) <= tol * abs(d)


@pytest.mark.parametrize("positive, tf_reference", [(False, 0.094886), (True, 0.095236)])
def test_paper_plant_one_micrometre_is_solved(two_mass, positive, tf_reference):
    res = cf.design_rest_to_rest(two_mass.sys, cf.rigid_translation(two_mass.sys, 1e-6),
                                 umax=500, friction=two_mass.friction, positive=positive)
    assert res.success
    # the independent dense LP found a solution at tf_reference: ctrlfric's minimum is
    # no later (up to the sampled grids' difference, 1e-4 relative)
    assert res.tf <= tf_reference * (1 + 1e-4)
    _independently_verified(res, 1e-6)


def test_frictionless_five_mass_chain_is_solved():
    sys = cf.mass_spring_chain([0.484801, 54.290197, 0.311017, 4.929279, 0.28098],
                               [232804.246, 5035.423, 672518.156, 200138.954])
    d = 0.020092880057766806
    with pytest.warns(cf.SamplingWarning, match="242.3 Hz"):  # N = 60 is coarse here
        res = cf.design_rest_to_rest(sys, cf.rigid_translation(sys, d), umax=302.9087,
                                     num_samples=60)
    assert res.success and res.tf <= 0.189031 * (1 + 1e-4)
    _independently_verified(res, d)


def test_highs_with_desensitization_does_not_crash():
    sys = cf.mass_spring_chain([4.261411, 1.940599, 0.391643], 132117.388)
    d = 0.305054848081373
    with pytest.warns(cf.SamplingWarning, match=r"num_samples >= \d+ resolves it"):
        res = cf.design_rest_to_rest(sys, cf.rigid_translation(sys, d), umax=2.2726,
                                     num_samples=200, solver="highs", desensitize="k")
    assert res.success
    _independently_verified(res, d)


def test_backward_sliding_design_is_not_a_success():
    # issue 9: a success whose body slid backwards between samples (1.4 % position error);
    # now the intersample cuts keep it sliding forward, and what the sampled input still
    # misses (a light body held by a constant input) is reported, never called verified
    sys = cf.mass_spring_chain([0.884692, 9.795128, 36.869167], [458691.278, 276423.268])
    d = 1.2774706703043447e-4
    kw = dict(umax=28.4992, friction=cf.Friction(2.970173, 2.935457), num_samples=100)
    with cf.config.use(**{"design.resample": 0}), pytest.warns(cf.VerificationWarning):
        res = cf.design_rest_to_rest(sys, cf.rigid_translation(sys, d), **kw)
    sim = cf.simulate_friction(res.sys, res.time, res.inputs_equivalent, res.friction,
                               method="ivp")
    error = np.max(np.abs(sim.final_state[:3] - d)) / d
    # the independent simulator agrees with the verdict: beyond the stated 1e-3 L
    assert res.success is False and error > 1e-3
    assert res.verification.nonlinear_backward_travel <= 1e-9
    # designed again at N = 200 (the default doublings), the stuck body's model error is
    # within the stated 1e-3 L, on the independent simulator too
    finer = cf.design_rest_to_rest(sys, cf.rigid_translation(sys, d), **kw)
    assert finer.success and finer.num_samples == 200 and finer.resampled_from == (100,)
    sim = cf.simulate_friction(finer.sys, finer.time, finer.inputs_equivalent,
                               finer.friction, method="ivp")
    assert np.max(np.abs(sim.final_state[:3] - d)) / d <= 1e-3


def test_touching_stick_design_is_verified_on_the_ivp_simulator():
    sys = cf.mass_spring_chain([0.148472, 1.884972], 151200.902)
    d = 5.213512991973134e-3
    res = cf.design_rest_to_rest(sys, cf.rigid_translation(sys, d), umax=4.6487,
                                 friction=cf.Friction(2.697512, 1.521909), positive=True,
                                 desensitize="k")
    assert res.success
    _independently_verified(res, d)


def test_negative_move_in_scientific_notation_from_the_cli(capsys):
    from ctrlfric.cli import main

    code = main(["design", "--masses", "1", "1", "--springs", "1", "--umax", "1",
                 "--distance", "-1e0", "--samples", "60", "--json"])
    assert code == 0
    capsys.readouterr()


def test_cli_reports_infeasible_and_solver_failures_apart(capsys):
    from ctrlfric.cli import main

    code = main(["design", "--masses", "1", "1", "--springs", "1", "--umax", "1",
                 "--distance", "1", "--samples", "40", "--positive"])
    assert code == 4 and "no solution" in capsys.readouterr().err
    code = main(["design", "--masses", "1", "1", "--springs", "1", "--umax", "-1",
                 "--distance", "1"])
    assert code == 2 and "error" in capsys.readouterr().err


def test_an_almost_feasible_interior_point_answer_is_solved_again_as_a_vertex():
    # a 5-mass desensitized chain of the large property profile: Clarabel's exact LP says
    # "AlmostSolved", but its input, propagated, missed the target by 1.5e-5 (the
    # verification failed); HiGHS finds t_f slightly out of reach and solves just above it.
    # Solved by Clarabel throughout here: the condensed LP of solver='auto' now keeps this
    # grid (its vertex far from the root stands) and meets the target itself
    case = Case(masses=[15.848931924611133, 1.0000000690775552, 1.6032743848477322, 1.0,
                        0.17876672593655338],
                springs=[36575.42406474512, 37675.62359197049, 100.0, 8764.995660787114],
                dampers=[0.0, 0.0, 0.0, 0.0], actuated=0, distance=-0.1884681516692893,
                umax=2.547317545720395, static=1.69821169714693, coulomb=1.4737502146180614,
                positive=False, desensitize="k", num_samples=395)
    sys_ = case.sys()
    kw = dict(umax=case.umax, friction=case.friction, num_samples=case.num_samples,
              desensitize="k")
    res = cf.design_rest_to_rest(sys_, cf.rigid_translation(sys_, case.distance),
                                 solver="clarabel", **kw)
    assert res.success, res.message
    assert "HiGHS" in res.solver_status
    assert check_success(case, res) == []
    auto = cf.design_rest_to_rest(sys_, cf.rigid_translation(sys_, case.distance), **kw)
    assert auto.success and auto.solver == "highs-condensed"
    assert check_success(case, auto) == [] and auto.verification.linear_error <= 1e-7


def test_a_stick_slip_chain_whose_breakaway_rows_pile_up_is_solved():
    # a 0.1 mm push of a 2.9 kg body with positive inputs, a 77 kg body behind it: the body
    # sticks and restarts at sample after sample, and the breakaway rows (force >= f_s at
    # each restart) piled up to 58 until the exact LP missed every t_f up to 13 s; the
    # property suite's reference LP is feasible at 3.8 s.  Kept sliding there instead
    case = Case(masses=[76.53621344886909, 2.8651049523583594, 0.4499352225136763,
                        0.4499352225136763],
                springs=[2441.116507925384, 308511.54225353844, 37897.99904248786],
                dampers=[0.1256122456524609, 1.146890749882262, 1.0000000690775552],
                actuated=1, distance=0.00010571997257204407, umax=28.339282403683946,
                static=1.4169641201841976, coulomb=1.0, positive=True, desensitize=None,
                num_samples=209)
    sys = case.sys()
    res = cf.design_rest_to_rest(sys, cf.rigid_translation(sys, case.distance),
                                 umax=case.umax, friction=case.friction, positive=True,
                                 num_samples=case.num_samples)
    assert res.success
    # the oracle's own ZOH propagation, input bounds, velocity between samples and its
    # solve_ivp stick-slip simulation
    assert check_success(case, res) == []


def test_a_certified_lower_end_bounds_the_lp_without_its_breakaway_rows():
    # A 2-mass positive-pulse chain whose search added a breakaway row where a provisional
    # solution stopped: with that row kept, 0.24405028 s was certified, yet the reference
    # LP (no breakaway row but the first, the velocity kept in continuous time) is
    # feasible 1e-6 below that lower end.  The certificate now holds against it.
    from oracles import refutes_certificate
    case = Case(masses=[4.140741280412032, 3.193389988718551], springs=[2182.3547657303748],
                dampers=[0.0], actuated=0, distance=0.002855170735428279,
                umax=22.91182607732904, static=1.4715277771173512,
                coulomb=1.043787422820473, positive=True, desensitize=None, num_samples=76)
    sys = case.sys()
    res = cf.design_rest_to_rest(sys, cf.rigid_translation(sys, case.distance),
                                 umax=case.umax, friction=case.friction, positive=True,
                                 num_samples=case.num_samples)
    assert res.success and check_success(case, res) == []
    assert res.tf_certified and refutes_certificate(case, res) is None
    assert res.tf < 0.2440500  # faster than the design certified with the row kept


def test_a_grid_that_spans_half_the_fastest_period_certifies_nothing():
    # 1 kg - 1e5 N/m - 1 kg: a 14 ms period, and 40 samples over about 1 s: a sampled input
    # can cancel that mode at one t_f and not at a slightly longer one, so the bracket of
    # the search is no certificate of the minimum
    sys = cf.mass_spring_chain([1.0, 1.0], 1e5)
    with pytest.warns(cf.SamplingWarning, match="half the period"):
        res = cf.design_rest_to_rest(sys, [0.3, 0.3, 0, 0], umax=1.0, num_samples=40)
    assert res.success and res.tf - res.tf_lower <= 1e-7 * res.tf
    assert not res.tf_certified
    assert "spans half the fastest period" in res.summary()
