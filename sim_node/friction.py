"""Joint friction: viscous, Coulomb and stiction (lecture: F = -D qd - c_s sgn(qd)).

Per joint i the friction torque [N m] is

    tau_f,i = -D_i qd_i - c_i s_i

where s_i in {-1, 0, +1} is the joint's *mode*, fixed for the duration of one integration
step (so the discontinuous sgn never switches inside an RK4 step):

- a joint that moves has s_i = sgn(qd_i) at the start of the step;
- a joint with stiction (breakaway_i > 0) whose velocity reaches or crosses zero during a
  step is clamped to qd_i = 0 (by a friction impulse that never adds kinetic energy, see
  FrictionalDynamics.end_step) and becomes *stuck* (s_i = 0). This velocity-zero-crossing
  detection is what keeps the joint from chattering around qd = 0;
- a stuck joint is held at rest (qdd_i = 0, see RigidBodyDynamics.locked) while the torque
  needed to hold it, |f_i| = |(M qdd + c + g - u)_i|, stays <= breakaway_i. When it exceeds
  breakaway_i the joint is released in the direction the net torque pushes it,
  s_i = -sgn(f_i), and kinetic Coulomb friction c_i opposes that motion.

The breakaway torque must be >= the Coulomb torque (static >= kinetic friction); it defaults
to the Coulomb torque.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from sim_node.dynamics import RigidBodyDynamics
from sim_node.errors import SimConfigError
from sim_node.validation import per_joint

FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]
PerJoint = float | Sequence[float] | FloatArray


@dataclass(frozen=True)
class Friction:
    """Friction coefficients, each a scalar (all joints) or one value per joint.

    viscous: D [N m s/rad] (revolute) or [N s/m] (prismatic), >= 0.
    coulomb: kinetic Coulomb torque c_s [N m] or force [N], >= 0.
    breakaway: static (breakaway) torque [N m] or force [N], >= coulomb; None -> coulomb.
    """

    viscous: PerJoint = 0.0
    coulomb: PerJoint = 0.0
    breakaway: PerJoint | None = None


class JointFriction:
    """Friction of every joint as arrays (nv,), with the mode bookkeeping of the module doc."""

    def __init__(self, friction: Friction, nv: int) -> None:
        self.viscous = per_joint("friction.viscous", friction.viscous, nv)
        self.coulomb = per_joint("friction.coulomb", friction.coulomb, nv)
        if friction.breakaway is None:
            self.breakaway = self.coulomb.copy()
        else:
            self.breakaway = per_joint("friction.breakaway", friction.breakaway, nv)
        for i in range(nv):
            if self.breakaway[i] < self.coulomb[i]:
                raise SimConfigError(
                    f"friction.breakaway[{i}] = {self.breakaway[i]}: must be >= "
                    f"friction.coulomb[{i}] = {self.coulomb[i]} (static >= kinetic friction)"
                )
        self.sticky: BoolArray = self.breakaway > 0.0
        """Joints with stiction (they can be stuck)."""
        self.has_stiction = bool(self.sticky.any())
        self.has_viscous = bool((self.viscous > 0.0).any())

    def modes_for(self, qd: FloatArray) -> FloatArray:
        """Modes s = sgn(qd) (0 = at rest: stuck, for a joint with stiction)."""
        return np.sign(qd)

    def crossings(self, qd: FloatArray, modes: FloatArray) -> BoolArray:
        """Sticky joints that were moving (mode != 0) and whose velocity reached 0 or changed
        sign against their mode during the step (velocity-zero-crossing detection)."""
        return self.sticky & (modes != 0.0) & (qd * modes <= 0.0)


class FrictionalDynamics:
    """qdd = f(q, qd) with the held effort, friction in the current modes and stuck joints locked.

    Call :meth:`begin_step` at the start of each integration step (breakaway test), use the
    instance as the integrators' acceleration function, and :meth:`end_step` on the result.
    """

    def __init__(
        self, dynamics: RigidBodyDynamics, friction: JointFriction, effort: list[FloatArray]
    ) -> None:
        self.dynamics = dynamics
        self.friction = friction
        self._effort = effort  # the simulator's one-element cell holding the held effort [N m]
        self.modes: FloatArray = np.zeros(dynamics.nv)
        self.stuck: BoolArray = np.zeros(dynamics.nv, dtype=bool)
        self._any_stuck = False

    def reset(self, qd: FloatArray) -> None:
        """Modes from the initial velocity (sticky joints at rest start stuck)."""
        self.modes = self.friction.modes_for(qd)
        self.stuck = self.friction.sticky & (self.modes == 0.0)
        self._any_stuck = bool(self.stuck.any())

    def begin_step(self, q: FloatArray, qd: FloatArray) -> None:
        """Breakaway test: release, one at a time (largest excess first), each stuck joint whose
        holding torque exceeds its breakaway torque, in the direction the net torque pushes it."""
        stuck = self.friction.sticky & (self.modes == 0.0)
        modes = self.modes.copy()
        breakaway = self.friction.breakaway
        for _ in range(self.dynamics.nv):
            if not stuck.any():
                break
            _, holding = self.dynamics.locked(q, qd, self._total_torque(qd, modes), stuck)
            excess = np.where(stuck, np.abs(holding) - breakaway, -np.inf)
            i = int(np.argmax(excess))
            if excess[i] <= 0.0:
                break
            modes[i] = -np.sign(holding[i])
            stuck[i] = False
        self.modes = modes
        self.stuck = stuck
        self._any_stuck = bool(stuck.any())

    def end_step(self, q: FloatArray, qd: FloatArray) -> FloatArray:
        """Clamp the sticky joints whose velocity crossed zero; returns the new qd.

        The clamp is an inelastic friction impulse, not a bare qd_i := 0: on a coupled arm,
        zeroing one velocity component can *raise* 0.5 qd^T M qd. With A = the crossing joints
        plus the joints already stuck (which must stay at rest), dqd = M^-1 S_A^T lambda with
        (M^-1)_AA lambda = -qd_A, which changes the kinetic energy by
        -0.5 qd_A^T ((M^-1)_AA)^-1 qd_A <= 0.
        """
        crossed = self.friction.crossings(qd, self.modes)
        if not crossed.any():
            return qd
        held = crossed | self.stuck
        minv = self.dynamics.inverse_mass_matrix(q)
        lam = np.linalg.solve(minv[np.ix_(held, held)], -qd[held])
        qd_new: FloatArray = qd + minv[:, held] @ lam
        qd_new[held] = 0.0
        return qd_new

    def sync_modes(self, qd: FloatArray) -> None:
        """Modes from the final velocity of a step (after clamping and joint stops)."""
        self.set_modes(np.where(self.friction.sticky, np.sign(qd), self.modes))

    def set_modes(self, modes: FloatArray) -> None:
        """Set the modes (and the stuck set they imply), e.g. to undo a discarded step."""
        self.modes = np.array(modes, dtype=np.float64)
        self.stuck = self.friction.sticky & (self.modes == 0.0)
        self._any_stuck = bool(self.stuck.any())

    def _total_torque(self, qd: FloatArray, modes: FloatArray) -> FloatArray:
        friction = self.friction
        return self._effort[0] - friction.viscous * qd - friction.coulomb * modes

    def __call__(self, q: FloatArray, qd: FloatArray) -> FloatArray:
        """qdd [rad/s^2] at (q, qd) with the modes fixed for the current step."""
        tau = self._total_torque(qd, self.modes)
        if self._any_stuck:
            return self.dynamics.locked(q, qd, tau, self.stuck)[0]
        return self.dynamics.aba(q, qd, tau)


def check_damping_stability(
    dynamics: RigidBodyDynamics,
    q: FloatArray,
    viscous: FloatArray,
    h: float,
    limit: float,
    integrator: str,
) -> None:
    """Raise SimConfigError if viscous damping is too stiff for the explicit step h [s] at q.

    The damped modes of M qdd = -D qd decay at the eigenvalues of D^1/2 M^-1 D^1/2 [1/s];
    an explicit integrator blows up when h * lambda_max exceeds its stability limit. Light
    links (the arm7 wrist has ~1e-4 kg m^2) make even modest damping stiff.
    """
    if not (viscous > 0.0).any():
        return
    root = np.sqrt(viscous)
    minv = dynamics.inverse_mass_matrix(q)
    rates = np.linalg.eigvalsh(root[:, None] * minv * root[None, :])
    worst = float(rates[-1]) * h
    if worst > limit:
        joint = int(np.argmax(viscous * np.diag(minv)))
        raise SimConfigError(
            f"friction.viscous[{joint}] = {viscous[joint]}: with an integration step of {h} s "
            f"the damping is numerically unstable for {integrator} at this configuration "
            f"(h * lambda_max = {worst:.3g} > {limit}); use more substeps (>= "
            f"{int(np.ceil(worst / limit))}x) or less damping"
        )
