"""Residual energy under parameter error (ctrlfric.studies.sweep), against the test's own
propagation."""

import numpy as np
import pytest
from oracles import Case, chain_matrices, propagate

import ctrlfric as cf


def _own_energy(res, factor):
    """Energy about the target at t_f with every spring scaled, by the test's own expm."""
    chain = cf.plant.chain_from_statespace(res.sys)
    springs = [factor * k for k in chain.springs]
    case = Case(masses=list(chain.masses), springs=springs, dampers=list(chain.dampers),
                actuated=chain.actuated, distance=0.0, umax=0.0, static=0.0, coulomb=0.0,
                positive=False, desensitize=None, num_samples=res.num_samples)
    A, B = chain_matrices(case)
    e = propagate(A, B, res.time, res.inputs_equivalent, 0.0)[:, -1] - res.final_state
    n = len(chain.masses)
    dq, dv = e[:n], e[n:]
    stretch = np.diff(dq)
    return 0.5 * np.sum(chain.masses * dv ** 2) + 0.5 * np.sum(np.array(springs) * stretch ** 2)


@pytest.fixture(scope="module")
def designs():
    sys = cf.mass_spring_chain([1, 1], 1.0)
    kw = dict(umax=1, num_samples=120)
    return (cf.design_rest_to_rest(sys, [1, 1, 0, 0], **kw),
            cf.design_rest_to_rest(sys, [1, 1, 0, 0], desensitize="k", **kw))


def test_sweep_matches_an_independent_propagation(designs):
    factors = [0.8, 0.95, 1.0, 1.1, 1.2]
    for res in designs:
        f, e = cf.residual_energy_sweep(res, "k", factors)
        np.testing.assert_array_equal(f, factors)
        own = np.array([_own_energy(res, x) for x in factors])
        np.testing.assert_allclose(e, own, rtol=1e-6, atol=1e-12)
    regular, desensitized = designs
    _, e_reg = cf.residual_energy_sweep(regular, "k", [0.8, 1.2])
    _, e_des = cf.residual_energy_sweep(desensitized, "k", [0.8, 1.2])
    assert np.all(e_des < e_reg)  # Figure 12: the desensitized input leaves less


def test_sweep_with_friction_runs_the_stick_slip_model(two_mass):
    res = cf.design_rest_to_rest(two_mass.sys, cf.rigid_translation(two_mass.sys, 0.01),
                                 umax=two_mass.umax, friction=two_mass.friction,
                                 num_samples=200)
    f, e = cf.residual_energy_sweep(res, "k", [1.0])
    assert e[0] == pytest.approx(res.residual_energy, rel=1e-9, abs=1e-15)


@pytest.mark.parametrize("factors", [[], [1.0, -0.5], [[1.0, 1.1]]])
def test_sweep_refuses_bad_factors(designs, factors):
    with pytest.raises(cf.CtrlfricError, match="positive multipliers"):
        cf.residual_energy_sweep(designs[0], "k", factors)
