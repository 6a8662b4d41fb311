"""Rigid-body dynamics for the simulator: u = M(q) qdd + c(q, qd) + g(q), via Pinocchio.

:class:`RigidBodyDynamics` owns its own ``pinocchio.Data`` (the robot's shared scratch is
left alone) and offers the forward dynamics the integrators call:

- :meth:`RigidBodyDynamics.aba`: qdd = ABA(q, qd, tau) [rad/s^2], all joints free;
- :meth:`RigidBodyDynamics.locked`: the same with some joints held at rest (stiction),
  qdd_S = 0, returning also the holding torque f_S = (M qdd + c + g - tau)_S [N m]
  the constraint must supply;
- energies [J] and the mass matrix for the joint stops.

ABA runs in Pinocchio's WORLD convention (:data:`ABA_CONVENTION`): the convention only names
the frame ABA's spatial quantities are expressed in, the joint accelerations are the same
(to rounding, ~1e-13 on arm7), and on arm7 it is ~8 % faster than the default LOCAL.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt
import pinocchio as pin

FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]

ABA_CONVENTION = pin.Convention.WORLD
"""The frame convention of every forward-dynamics call of the simulator."""


class RigidBodyDynamics:
    """Forward dynamics, mass matrix and energies of one Pinocchio model (nq == nv)."""

    def __init__(self, model: Any) -> None:
        self.model = model
        self.data = model.createData()
        self.nv: int = int(model.nv)
        self._upper: BoolArray = np.triu(np.ones((self.nv, self.nv), dtype=bool))

    def aba(self, q: FloatArray, qd: FloatArray, tau: FloatArray) -> FloatArray:
        """qdd [rad/s^2] = M^-1 (tau - c - g) by the articulated-body algorithm."""
        return pin.aba(self.model, self.data, q, qd, tau, ABA_CONVENTION)

    def mass_matrix(self, q: FloatArray) -> FloatArray:
        """The joint-space inertia matrix M(q) (nv, nv), symmetric (CRBA)."""
        return self._symmetric(pin.crba(self.model, self.data, q))

    def inverse_mass_matrix(self, q: FloatArray) -> FloatArray:
        """M(q)^-1 (nv, nv), symmetric (Pinocchio's computeMinverse)."""
        return self._symmetric(pin.computeMinverse(self.model, self.data, q))

    def _symmetric(self, upper: FloatArray) -> FloatArray:
        # Pinocchio may fill only the upper triangle; mirror it (np.triu is slow here)
        return np.where(self._upper, upper, upper.T)

    def bias(self, q: FloatArray, qd: FloatArray) -> FloatArray:
        """c(q, qd) + g(q) [N m] (RNEA with zero acceleration)."""
        return np.array(pin.nonLinearEffects(self.model, self.data, q, qd))

    def locked(
        self, q: FloatArray, qd: FloatArray, tau: FloatArray, stuck: BoolArray
    ) -> tuple[FloatArray, FloatArray]:
        """Forward dynamics with the joints in ``stuck`` held at rest (their qd must be 0).

        Solves M_FF qdd_F = (tau - c - g)_F with qdd_S = 0 and returns
        (qdd (nv,), holding (nv,)) where holding_S = (M qdd + c + g - tau)_S is the torque
        [N m] the stiction must supply at each stuck joint (0 at the free joints).
        """
        m = self.mass_matrix(q)
        rhs = tau - self.bias(q, qd)
        free = ~stuck
        qdd = np.zeros(self.nv)
        if free.any():
            qdd[free] = np.linalg.solve(m[np.ix_(free, free)], rhs[free])
        holding = np.zeros(self.nv)
        holding[stuck] = m[stuck] @ qdd - rhs[stuck]
        return qdd, holding

    def kinetic_energy(self, q: FloatArray, qd: FloatArray) -> float:
        """0.5 qd^T M(q) qd [J]."""
        return float(pin.computeKineticEnergy(self.model, self.data, q, qd))

    def potential_energy(self, q: FloatArray) -> float:
        """Gravitational potential energy [J] (Pinocchio's convention: -sum m_i g^T c_i)."""
        return float(pin.computePotentialEnergy(self.model, self.data, q))

    def energy(self, q: FloatArray, qd: FloatArray) -> float:
        """Kinetic plus potential energy [J]."""
        return float(pin.computeMechanicalEnergy(self.model, self.data, q, qd))

    def energies(self, q: FloatArray, qd: FloatArray) -> tuple[float, float]:
        """(kinetic, potential) energy [J] from one Pinocchio pass."""
        pin.computeMechanicalEnergy(self.model, self.data, q, qd)
        return float(self.data.kinetic_energy), float(self.data.potential_energy)
