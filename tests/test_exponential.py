"""ZOH flows in any state basis (ctrlfric.model.exponential), against the chain's own
exponentials: scipy's expm in the chain's position-velocity basis, scaled so that the
matrix is balanced, then carried into the random basis."""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from oracles import random_basis
from scipy.linalg import expm

import ctrlfric as cf
from ctrlfric.model.exponential import modal_basis, zoh_flows


def _chain_flow(chain, tau):
    """``(Phi, Gamma)`` of the chain over ``tau`` in its own basis, by expm of the
    augmented matrix with the velocities scaled by the fastest frequency."""
    A, B = np.asarray(chain.A, float), np.asarray(chain.B, float)
    n = A.shape[0]
    w = max(np.abs(np.linalg.eigvals(A)).max(), 1.0)
    scale = np.r_[np.ones(n // 2), np.full(n // 2, w)]
    aug = np.zeros((n + 1, n + 1))
    aug[:n, :n] = A * scale[None, :] / scale[:, None]
    aug[:n, n:] = B / scale[:, None]
    E = expm(aug * tau)
    return E[:n, :n] * scale[:, None] / scale[None, :], E[:n, n:] * scale[:, None]


@settings(max_examples=12, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(masses=st.lists(st.floats(0.1, 10.0), min_size=2, max_size=4),
       stiffness=st.floats(1e2, 1e6), periods=st.floats(0.5, 5.0),
       seed=st.integers(0, 10**6))
def test_flows_in_a_random_basis_are_the_chains_own(masses, stiffness, periods, seed):
    chain = cf.mass_spring_chain(masses, [stiffness] * (len(masses) - 1))
    A, B = np.asarray(chain.A, float), np.asarray(chain.B, float)
    T = random_basis(A.shape[0], seed)
    Ti = np.linalg.inv(T)
    Az, Bz = T @ A @ Ti, T @ B
    tau = periods * 2 * np.pi / np.abs(np.linalg.eigvals(A)).max()
    Phi_c, Gam_c = _chain_flow(chain, tau)
    Phi, Gam = zoh_flows(Az, Bz, [tau])[0]
    ref_phi, ref_gam = T @ Phi_c @ Ti, T @ Gam_c
    # the matrix in the random basis is itself only known to eps |T| |A| |T^-1|, its
    # exponential to that times the flow's sensitivity: on 200 random chains of this kind
    # the modal basis missed by 5e-11 (median) to 1.4e-7 of the flow's size, plain expm
    # by 5e-9 to 5e-4
    assert np.abs(Phi - ref_phi).max() <= 1e-6 * np.abs(ref_phi).max()
    assert np.abs(Gam - ref_gam).max() <= 1e-6 * np.abs(ref_gam).max() + 1e-12 * tau


def test_plain_expm_loses_digits_where_the_modal_basis_does_not():
    # the property suite's 1 : 1.23 kg chain on 4.3e5 N/m in a random basis: expm of the
    # matrix as given misses the flow by 1e-5 of its size, the modal basis by 1e-7 or less
    chain = cf.mass_spring_chain([1.0, 1.228888839287456], 434744.2981958065)
    A, B = np.asarray(chain.A, float), np.asarray(chain.B, float)
    T = random_basis(4, 4)
    Ti = np.linalg.inv(T)
    Az = T @ A @ Ti
    tau = 0.7809 / 45
    ref = T @ _chain_flow(chain, tau)[0] @ Ti
    size = np.abs(ref).max()
    assert np.abs(expm(Az * tau) - ref).max() > 1e-6 * size
    assert np.abs(zoh_flows(Az, T @ B, [tau])[0][0] - ref).max() < 1e-7 * size
    assert modal_basis(Az) is not None


def test_a_balanced_matrix_keeps_plain_expm():
    chain = cf.mass_spring_chain([1.0, 2.0, 0.5], [1e4, 3e5])
    A, B = np.asarray(chain.A, float), np.asarray(chain.B, float)
    assert modal_basis(A) is None
    Phi, Gam = zoh_flows(A, B, [0.01])[0]
    aug = np.zeros((7, 7))
    aug[:6, :6], aug[:6, 6:] = A, B
    E = expm(aug * 0.01)
    assert np.array_equal(Phi, E[:6, :6]) and np.array_equal(Gam, E[:6, 6:])


def test_a_double_integrator_in_closed_form():
    Phi, Gam = zoh_flows([[0.0, 1.0], [0.0, 0.0]], [[0.0], [0.5]], [3.0])[0]
    assert Phi == pytest.approx(np.array([[1.0, 3.0], [0.0, 1.0]]), abs=1e-15)
    assert Gam.ravel() == pytest.approx([0.5 * 0.5 * 9.0, 0.5 * 3.0], abs=1e-15)
