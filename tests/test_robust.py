"""Range-robust designs (ctrlfric.model.robust) and their study (ctrlfric.studies.tradeoff)."""

import numpy as np
import pytest
from oracles import Case, chain_matrices, propagate

import ctrlfric as cf


def _copy_final_states(res, factor):
    """Final state of the design's LP input on the chain with every spring scaled,
    propagated with the test's own matrices (frictionless)."""
    chain = cf.plant.chain_from_statespace(res.sys)
    case = Case(masses=list(chain.masses), springs=[factor * k for k in chain.springs],
                dampers=list(chain.dampers), actuated=chain.actuated, distance=0.0, umax=0.0,
                static=0.0, coulomb=0.0, positive=False, desensitize=None,
                num_samples=res.num_samples)
    A, B = chain_matrices(case)
    return propagate(A, B, res.time, res.inputs, 0.0)[:, -1]


def test_every_copy_ends_in_its_box():
    sys = cf.mass_spring_chain([1, 1], 1.0)
    factors, tol = (0.8, 1.25), 0.02
    res = cf.design_rest_to_rest(sys, [1, 1, 0, 0], umax=1, num_samples=120,
                                 robust=cf.RangeRobustness("k", factors, tol))
    assert res.success and res.robust.factors == factors
    L, T = res.manoeuvre.length, res.manoeuvre.time_scale
    box = np.r_[np.full(2, tol * L), np.full(2, tol * L / T)]
    for f in factors:
        error = np.abs(_copy_final_states(res, f) - res.final_state)
        assert np.all(error <= box * (1 + 1e-6) + 1e-9), (f, error, box)
    # the nominal copy is exact
    assert np.max(np.abs(_copy_final_states(res, 1.0) - res.final_state)) < 1e-6
    regular = cf.design_rest_to_rest(sys, [1, 1, 0, 0], umax=1, num_samples=120)
    worst = max(np.max(np.abs(_copy_final_states(regular, f) - res.final_state) / box)
                for f in factors)
    assert worst > 1  # the regular design leaves some copy outside the box


def test_multi_model_stacks_scaled_copies():
    chain = cf.MassSpringChain([2.0, 3.0], 7.0)
    mm = cf.model.robust.multi_model(chain.statespace(), cf.RangeRobustness("k", (0.5, 2.0), 0.1))
    A = np.asarray(mm.sys.A)
    assert A.shape == (12, 12) and not mm.condense
    # the second copy's spring is twice the nominal one: -k/m1 in the velocity row
    assert A[2, 0] == pytest.approx(-7.0 / 2.0) and A[10, 8] == pytest.approx(-14.0 / 2.0)
    np.testing.assert_array_equal(mm.final_tolerance(), np.r_[np.zeros(4), np.full(8, 0.1)])
    np.testing.assert_array_equal(mm.extend([1, 2, 3, 4]), np.tile([1, 2, 3, 4], 3))


def test_range_robust_trades_tf_against_residual():
    ex = cf.paper.two_mass_example()
    target = cf.rigid_translation(ex.sys, 0.1)
    factors = (0.8, 0.9, 1.1, 1.2)
    kw = dict(umax=500, friction=ex.friction, num_samples=200)
    regular = cf.design_rest_to_rest(ex.sys, target, **kw)
    loose = cf.design_rest_to_rest(ex.sys, target, robust=cf.RangeRobustness("k", factors, 0.05),
                                   **kw)
    tight = cf.design_rest_to_rest(ex.sys, target, robust=cf.RangeRobustness("k", factors, 0.005),
                                   **kw)
    assert loose.success and tight.success
    assert regular.tf < loose.tf < tight.tf
    # independent: residual energy of the scaled plants in the stick-slip simulator
    for res in (loose, tight):
        _, e = cf.residual_energy_sweep(res, "k", factors)
        _, e_reg = cf.residual_energy_sweep(regular, "k", factors)
        assert e.max() < e_reg.max()
    _, e_loose = cf.residual_energy_sweep(loose, "k", factors)
    _, e_tight = cf.residual_energy_sweep(tight, "k", factors)
    assert e_tight.max() < e_loose.max()


def test_range_robust_bad_spec():
    with pytest.raises(cf.ModelError, match="positive"):
        cf.RangeRobustness("k", (0.8, -1.0), 0.01)
    ex = cf.paper.floating_oscillator()
    with pytest.raises(cf.CtrlfricError, match="not both"):
        cf.design_rest_to_rest(ex.sys, [1, 1, 0, 0], umax=1, desensitize="k",
                               robust=cf.RangeRobustness())


def test_robust_tradeoff_figure():
    sys = cf.mass_spring_chain([1, 1], 1.0)
    tr = cf.robust_tradeoff(sys, [1, 1, 0, 0], umax=1, tolerances=(0.05, 0.01),
                            num_samples=100)
    assert tr.labels == ["regular", "sensitivity (k)", "range tol=0.05", "range tol=0.01"]
    assert tr.tf[0] < tr.tf[2] < tr.tf[3]          # tighter box, longer manoeuvre
    assert tr.worst_energy[3] < tr.worst_energy[2] < tr.worst_energy[0]
    assert tr.energies.shape == (4, 4)
    assert "range tol=0.01" in tr.table()
    line = tr.plot().lines[0, 0][0]  # the range-robust designs: t_f against worst energy
    np.testing.assert_array_equal(line.get_xdata(), tr.tf[2:])
    np.testing.assert_array_equal(line.get_ydata(), tr.worst_energy[2:])
