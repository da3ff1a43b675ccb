"""Property tests (hypothesis): RNEA splits into M qdd + C qd + G, and energy balance
dT/dt = qd^T (tau - G) - qd^T C qd + 1/2 qd^T M_dot qd holds as qd^T tau - dU/dt."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import robotik.dynamics as dyn
from robotik import models

ROBOT = models.ur5().with_friction(0.0, 0.0)
vectors = arrays(np.float64, 6, elements=st.floats(-3.0, 3.0))


@given(vectors, vectors, vectors)
def test_rnea_is_sum_of_terms(q, qd, qdd) -> None:
    M = ROBOT.mass_matrix(q)
    C = ROBOT.coriolis_matrix(q, qd)
    G = ROBOT.gravity_torques(q)
    # torques of at most a few hundred N m, formed in two ways: rounding ~ n eps |terms|,
    # below 1e-13 N m (3e-14 observed over 400 states)
    np.testing.assert_allclose(ROBOT.inverse_dynamics(q, qd, qdd), M @ qdd + C @ qd + G,
                               rtol=0, atol=1e-12)


@given(vectors, vectors)
def test_qd_skew_identity(q, qd) -> None:
    # qd^T (M_dot - 2 C) qd = 0 for the Christoffel C
    dM = dyn.mass_matrix_derivatives(ROBOT, q)
    Mdot = np.einsum("kij,k->ij", dM, qd)
    # an exact identity: only rounding of the O(100) products remains (3e-14 observed)
    assert abs(qd @ (Mdot - 2 * ROBOT.coriolis_matrix(q, qd)) @ qd) < 1e-11


@given(vectors, vectors, vectors)
def test_power_balance(q, qd, tau) -> None:
    # dE/dt = qd^T tau for a frictionless robot (E = T + U)
    qdd = ROBOT.forward_dynamics(q, qd, tau)
    h = 1e-6
    e_plus = dyn.mechanical_energy(ROBOT, q + h * qd, qd + h * qdd)
    e_minus = dyn.mechanical_energy(ROBOT, q - h * qd, qd - h * qdd)
    # central difference: rounding eps |E| / h with |E| up to ~100 J gives ~2e-8 (3e-8
    # observed), the O(h^2) truncation is far below it
    np.testing.assert_allclose((e_plus - e_minus) / (2 * h), qd @ tau, rtol=0, atol=1e-6)
