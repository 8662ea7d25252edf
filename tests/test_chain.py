import control as ct
import numpy as np
import pytest

import ctrlfric as cf


def test_statespace_layout():
    sys = cf.mass_spring_chain([80, 100], 111111.1111)
    assert isinstance(sys, ct.StateSpace)
    assert sys.state_labels == ["x1", "x2", "v1", "v2"]
    assert sys.input_labels == ["u"]
    assert sys.output_labels == ["x1", "x2"]
    k = 111111.1111
    # Eq. (14): m1 x1'' = -k (x1 - x2) + u, m2 x2'' = k (x1 - x2)
    np.testing.assert_allclose(sys.A[2], [-k / 80, k / 80, 0, 0])
    np.testing.assert_allclose(sys.A[3], [k / 100, -k / 100, 0, 0])
    np.testing.assert_allclose(sys.B.ravel(), [0, 0, 1 / 80, 0])


def test_per_link_values_and_actuated():
    chain = cf.MassSpringChain([1, 2, 3], [10, 20], dampers=[0.1, 0.2], actuated=1)
    np.testing.assert_allclose(chain.K, [[10, -10, 0], [-10, 30, -20], [0, -20, 20]])
    np.testing.assert_allclose(chain.C, [[0.1, -0.1, 0], [-0.1, 0.3, -0.2], [0, -0.2, 0.2]])
    A, B = chain.matrices()
    assert np.flatnonzero(B.ravel()).tolist() == [4]


@pytest.mark.parametrize("kwargs, match", [
    (dict(masses=[1, 0], springs=1), "mass must be positive"),
    (dict(masses=[1, 1], springs=-1), "springs must be positive"),
    (dict(masses=[1, 1], springs=[1, 2]), "one per link"),
    (dict(masses=[1, np.nan], springs=1), "NaN"),
    (dict(masses=[1, 1], springs=np.inf), "NaN or inf"),
    (dict(masses=[1, 1], springs=1, actuated=2), "actuated"),
])
def test_bad_chain(kwargs, match):
    with pytest.raises(cf.ModelError, match=match):
        cf.MassSpringChain(**kwargs)


def test_scaled_parameters():
    chain = cf.MassSpringChain([1, 2], 3.0)
    assert chain.scaled("k", 2).springs.tolist() == [6.0]
    assert chain.scaled("m2", 0.5).masses.tolist() == [1.0, 1.0]
    with pytest.raises(cf.ModelError, match="unknown parameter"):
        chain.scaled("q1", 2)


def test_friction_validation():
    assert cf.Friction(137, 111).static == 137.0
    with pytest.raises(cf.ModelError, match="at least the Coulomb"):
        cf.Friction(100, 111)
    with pytest.raises(cf.ModelError, match="nonnegative"):
        cf.Friction(1, -1)
    with pytest.raises(cf.ModelError, match="finite"):
        cf.Friction(np.nan, 1)
