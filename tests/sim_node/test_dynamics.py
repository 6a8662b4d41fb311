"""RigidBodyDynamics against robot_model and the lecture's Example 1."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from sim_node.dynamics import RigidBodyDynamics


def test_locked_joint_on_prismatic2_closed_form(prismatic2: Any) -> None:
    # Example 1, [[m1 + m2, m2], [m2, m2]] qdd = u with m1 = 2, m2 = 1 (bundled URDF): with
    # carriage 1 held, u2 accelerates carriage 2 at u2 / m2 and the hold must push with u2
    dyn = RigidBodyDynamics(prismatic2.model)
    u2 = 1.5
    stuck = np.array([True, False])
    qdd, holding = dyn.locked(np.zeros(2), np.zeros(2), np.array([0.0, u2]), stuck)
    np.testing.assert_allclose(qdd, [0.0, u2 / 1.0], atol=1e-12)
    np.testing.assert_allclose(holding, [u2, 0.0], atol=1e-12)


def test_locked_satisfies_the_equation_of_motion(arm7: Any) -> None:
    rng = np.random.default_rng(2)
    dyn = RigidBodyDynamics(arm7.model)
    for _ in range(20):
        q = rng.uniform(arm7.lower_limits, arm7.upper_limits)
        stuck = rng.uniform(size=7) < 0.4
        qd = np.where(stuck, 0.0, rng.normal(0.0, 1.0, 7))
        tau = rng.normal(0.0, 5.0, 7)
        qdd, holding = dyn.locked(q, qd, tau, stuck)
        assert np.all(qdd[stuck] == 0.0) and np.all(holding[~stuck] == 0.0)
        # M qdd + c + g = tau + holding, with robot_model's M, c, g
        lhs = arm7.mass_matrix(q) @ qdd + arm7.coriolis(q, qd) + arm7.gravity(q)
        np.testing.assert_allclose(lhs, tau + holding, atol=1e-9)
        if not stuck.any():
            np.testing.assert_allclose(qdd, arm7.forward_dynamics(q, qd, tau), atol=1e-9)


def test_matrices_and_energies_match_robot_model(arm7: Any) -> None:
    dyn = RigidBodyDynamics(arm7.model)
    q = np.array([0.3, 0.9, -0.4, 0.9, 0.2, -0.5, 0.1])
    qd = np.linspace(-1.0, 1.0, 7)
    m = dyn.mass_matrix(q)
    np.testing.assert_allclose(m, arm7.mass_matrix(q), atol=1e-12)
    np.testing.assert_allclose(m, m.T, atol=0)
    np.testing.assert_allclose(dyn.inverse_mass_matrix(q) @ m, np.eye(7), atol=1e-9)
    np.testing.assert_allclose(dyn.bias(q, qd), arm7.coriolis(q, qd) + arm7.gravity(q), atol=1e-10)
    kinetic, potential = dyn.energies(q, qd)
    assert kinetic == pytest.approx(arm7.kinetic_energy(q, qd), rel=1e-12)
    assert potential == pytest.approx(arm7.potential_energy(q), rel=1e-12)
    assert dyn.energy(q, qd) == pytest.approx(kinetic + potential, rel=1e-12)
    assert kinetic == pytest.approx(0.5 * qd @ m @ qd, rel=1e-12)


def test_aba_solves_the_equation_of_motion(arm7: Any) -> None:
    # the WORLD-convention ABA of the simulator against M qdd + c + g = tau (CRBA and RNEA)
    rng = np.random.default_rng(5)
    dyn = RigidBodyDynamics(arm7.model)
    for _ in range(20):
        q = rng.uniform(arm7.lower_limits, arm7.upper_limits)
        qd, tau = rng.normal(0.0, 1.0, 7), rng.normal(0.0, 5.0, 7)
        qdd = dyn.aba(q, qd, tau)
        lhs = arm7.mass_matrix(q) @ qdd + arm7.coriolis(q, qd) + arm7.gravity(q)
        np.testing.assert_allclose(lhs, tau, atol=1e-9)
