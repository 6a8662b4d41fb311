"""The forward-dynamics simulator: qdd = M(q)^-1 (u - c(q, qd) - g(q) + tau_friction), integrated.

Usage::

    from sim_node.simulator import Simulator
    sim = Simulator(robot, dt=1e-3, integrator="rk4")
    sim.reset(q0)
    for _ in range(1000):
        q_meas, qd_meas = sim.measure()
        sim.step(controller(q_meas, qd_meas))

One :meth:`Simulator.step` holds the effort u for ``dt`` [s], split into ``substeps`` equal
integration steps. Per integration step, in this order: friction modes and the breakaway
test (sim_node.friction), the integrator (sim_node.integrators), the velocity-zero-crossing
clamp of sticky joints, the joint stops (sim_node.limits). The effort is saturated at the
robot's effort limits before the step. Measurements (sim_node.sensors) are taken after it.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from sim_node.dynamics import ABA_CONVENTION, RigidBodyDynamics
from sim_node.errors import SimConfigError, SimDivergedError, SimInputError
from sim_node.friction import (
    Friction,
    FrictionalDynamics,
    JointFriction,
    check_damping_stability,
)
from sim_node.integrators import DAMPING_STABILITY_LIMIT, INTEGRATORS, Acceleration
from sim_node.limits import EffortSaturation, JointStops
from sim_node.sensors import JointSensors
from sim_node.validation import (
    check_finite,
    count,
    non_negative_float,
    per_joint,
    positive_float,
    state_vector,
)

FloatArray = npt.NDArray[np.float64]


class Simulator:
    """Fixed-step rigid-body simulator of a robot_model.Robot (revolute/prismatic joints).

    Args:
        robot: a robot_model.Robot (nq == nv).
        dt: step [s] of :meth:`step` (> 0).
        integrator: "rk4", "semi_implicit_euler" or "euler" (explicit).
        substeps: integration steps per :meth:`step` (>= 1), each of dt / substeps.
        friction: None (frictionless) or :class:`sim_node.friction.Friction`.
        position_limits: hard stops at robot.lower_limits / upper_limits (sim_node.limits).
        saturate_effort: clip u to +-robot.effort_limits before applying it.
        noise_std: Gaussian measurement noise std per joint (scalar or (nv,)) on the measured
            positions [rad|m]; also on the velocities [rad/s|m/s] unless velocity_noise_std.
        delay_steps: measure() returns the measurement of this many steps ago (>= 0).
        seed: seed of the measurement noise.
        payload_mass: point mass [kg] at the end effector (robot.with_payload), >= 0.
        velocity_noise_std: std of the velocity noise; None -> noise_std.
    """

    def __init__(
        self,
        robot: Any,
        *,
        dt: float = 1e-3,
        integrator: str = "rk4",
        substeps: int = 1,
        friction: Friction | None = None,
        position_limits: bool = True,
        saturate_effort: bool = True,
        noise_std: Any = 0.0,
        delay_steps: int = 0,
        seed: int = 0,
        payload_mass: float = 0.0,
        velocity_noise_std: Any = None,
    ) -> None:
        self.dt = positive_float("dt", dt)
        if integrator not in INTEGRATORS:
            raise SimConfigError(
                f"integrator = {integrator!r}: must be one of {sorted(INTEGRATORS)}"
            )
        self.integrator = integrator
        self.substeps = count("substeps", substeps, minimum=1)
        self.delay_steps = count("delay_steps", delay_steps, minimum=0)
        self.seed = count("seed", seed, minimum=0)
        mass = non_negative_float("payload_mass", payload_mass)
        if friction is not None and not isinstance(friction, Friction):
            raise SimConfigError(f"friction = {friction!r}: must be None or a Friction")
        if int(robot.nq) != int(robot.nv):
            raise SimConfigError(
                f"robot {robot.name}: nq = {robot.nq} != nv = {robot.nv}; only revolute and "
                "prismatic joints are supported"
            )
        self.robot = robot.with_payload(mass) if mass > 0.0 else robot
        self.payload_mass = mass
        self.joint_names: tuple[str, ...] = tuple(self.robot.joint_names)
        n = self.nv = int(self.robot.nv)
        position_std = per_joint("noise_std", noise_std, n)
        velocity_std = (
            position_std
            if velocity_noise_std is None
            else per_joint("velocity_noise_std", velocity_noise_std, n)
        )

        self._dynamics = RigidBodyDynamics(self.robot.model)
        # the applied (saturated) effort [N m|N], in a one-element cell that the acceleration
        # functions read: a step puts a new array in (no copy back and forth), a discarded step
        # puts the old one back
        self._effort: list[FloatArray] = [np.zeros(n)]
        self._shape = (n,)
        self._all_true = np.ones(n, dtype=bool).tobytes()
        self._h = self.dt / self.substeps
        self._integrate = INTEGRATORS[integrator](self._h, n).step

        joint_friction = JointFriction(friction, n) if friction is not None else None
        self._friction: FrictionalDynamics | None = None
        self._accel: Acceleration
        if joint_friction is not None and (
            joint_friction.has_stiction or joint_friction.has_viscous
        ):
            self._friction = FrictionalDynamics(self._dynamics, joint_friction, self._effort)
            self._accel = self._friction
        else:
            self._accel = self._frictionless_accel()
        self._stiction = self._friction is not None and bool(
            joint_friction is not None and joint_friction.has_stiction
        )

        self._plain = self._friction is None and self.substeps == 1
        self._stops: JointStops | None = None
        if position_limits:
            stops = JointStops(self._dynamics, self.robot.lower_limits, self.robot.upper_limits)
            self._stops = stops if stops.enabled else None
        self._saturation = (
            EffortSaturation(self.robot.effort_limits) if saturate_effort else None
        )
        self._effort_bound: FloatArray = np.full(n, np.finfo(np.float64).max)
        if self._saturation is not None:
            self._effort_bound = np.minimum(self._saturation.limit, self._effort_bound)
        self._sensors: JointSensors | None = None
        if self.delay_steps > 0 or (position_std > 0).any() or (velocity_std > 0).any():
            self._sensors = JointSensors(position_std, velocity_std, self.delay_steps, self.seed)

        self._q: FloatArray = np.zeros(n)
        self._qd: FloatArray = np.zeros(n)
        self._qdd: FloatArray = np.zeros(n)
        self._t0 = 0.0
        self._steps = 0
        if self._stops is not None:  # start at q = 0, moved inside the limits if needed
            self.reset(np.clip(np.zeros(n), self._stops.lower, self._stops.upper))
        else:
            self.reset(np.zeros(n))

    def _frictionless_accel(self) -> Acceleration:
        """qdd = ABA(q, qd, applied effort): the hot path, one Python call into Pinocchio."""
        aba, convention = pin.aba, ABA_CONVENTION
        model, data = self._dynamics.model, self._dynamics.data
        effort = self._effort

        def accel(q: FloatArray, qd: FloatArray) -> FloatArray:
            return aba(model, data, q, qd, effort[0], convention)

        return accel

    # --- state -------------------------------------------------------------------------

    def reset(self, q: Any, qd: Any = None, t: float = 0.0) -> None:
        """Set the true state: q [rad|m], qd [rad/s|m/s] (default 0), time t [s].

        Raises SimInputError for wrong sizes, non-finite values, or (with position_limits)
        a position outside the joint limits; SimConfigError if the viscous friction is too
        stiff for the integration step at q (see friction.check_damping_stability). The
        effort is reset to 0 and the sensors' delay line is filled with a measurement of
        this state.
        """
        n = self.nv
        q_arr = state_vector("q", q, n, self.joint_names)
        qd_arr = np.zeros(n) if qd is None else state_vector("qd", qd, n, self.joint_names)
        try:
            t_value = float(t)
        except (TypeError, ValueError) as exc:
            raise SimInputError(f"t: expected a number [s], got {t!r}") from exc
        if not np.isfinite(t_value):
            raise SimInputError(f"t = {t_value}: must be finite")
        if self._stops is not None:
            for i in range(n):
                lo, hi = self._stops.lower[i], self._stops.upper[i]
                if not lo <= q_arr[i] <= hi:
                    raise SimInputError(
                        f"q[{i}] (joint {self.joint_names[i]}) = {q_arr[i]}: outside the joint "
                        f"limits [{lo}, {hi}]"
                    )
        if self._friction is not None:
            check_damping_stability(
                self._dynamics,
                q_arr,
                self._friction.friction.viscous,
                self._h,
                DAMPING_STABILITY_LIMIT[self.integrator],
                self.integrator,
            )
        self._q, self._qd = q_arr, qd_arr
        self._t0, self._steps = t_value, 0
        self._effort[0] = np.zeros(n)
        if self._friction is not None:
            self._friction.reset(qd_arr)
            self._friction.begin_step(q_arr, qd_arr)
            self._qdd = np.array(self._accel(q_arr, qd_arr))
            self._friction.reset(qd_arr)
        else:
            self._qdd = np.array(self._accel(q_arr, qd_arr))
        if self._sensors is not None:
            self._sensors.reset(q_arr, qd_arr)

    @property
    def t(self) -> float:
        """Simulation time [s] (t at reset + steps * dt)."""
        return self._t0 + self._steps * self.dt

    @property
    def steps(self) -> int:
        """Number of steps since reset."""
        return self._steps

    @property
    def q(self) -> FloatArray:
        """True joint positions [rad|m] (copy)."""
        return self._q.copy()

    @property
    def qd(self) -> FloatArray:
        """True joint velocities [rad/s|m/s] (copy)."""
        return self._qd.copy()

    @property
    def qdd(self) -> FloatArray:
        """Acceleration [rad/s^2] at the start of the last integration step (copy); after
        reset, the acceleration of the reset state under zero effort."""
        return self._qdd.copy()

    @property
    def applied_effort(self) -> FloatArray:
        """Effort of the last step after saturation [N m|N] (copy; 0 after reset)."""
        return self._effort[0].copy()

    def measure(self) -> tuple[FloatArray, FloatArray]:
        """(q_meas, qd_meas): the state with measurement noise and delay as configured."""
        if self._sensors is None:
            return self._q.copy(), self._qd.copy()
        return self._sensors.measure()

    def energy(self) -> float:
        """Kinetic plus gravitational potential energy of the true state [J]."""
        return self._dynamics.energy(self._q, self._qd)

    # --- stepping ------------------------------------------------------------------------

    def _substeps(
        self, q: FloatArray, qd: FloatArray
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """The general step: ``substeps`` integration steps with friction events and stops."""
        integrate, accel, stops = self._integrate, self._accel, self._stops
        events = self._friction if self._stiction else None  # stiction: modes and clamps
        a0 = self._qdd
        for _ in range(self.substeps):
            if events is not None:
                events.begin_step(q, qd)
            q, qd, a0 = integrate(q, qd, accel)
            if events is not None:
                qd = events.end_step(q, qd)
            if stops is not None and stops.violated(q):
                q, qd = stops.enforce(q, qd)
            if events is not None:
                events.sync_modes(qd)
        return q, qd, a0

    def step(self, u: Any) -> None:
        """Advance by dt holding the effort u [N m|N] (nv,).

        Raises SimInputError (wrong size, non-finite u) or SimDivergedError (the integration
        produced a non-finite state); in both cases the state is left untouched.
        """
        try:
            effort = np.array(u, dtype=np.float64)  # a copy: the caller may reuse u
        except (TypeError, ValueError) as exc:
            raise SimInputError(f"u: expected {self.nv} numbers [N m], got {u!r}") from exc
        if effort.shape != self._shape:
            raise SimInputError(
                f"u: expected shape ({self.nv},) (one effort per joint), got shape {effort.shape}"
            )
        # One test for the common case: |u| <= bound holds only for a finite u inside the
        # effort limits (bound = the limit, or the largest float where nothing saturates).
        if (np.abs(effort) <= self._effort_bound).tobytes() != self._all_true:
            check_finite("u", effort, self.joint_names)
            if self._saturation is not None:
                self._saturation.saturate(effort, effort)
        cell = self._effort
        previous = cell[0]
        cell[0] = effort

        saved_modes = None
        if self._plain:  # frictionless, one integration step per dt: the hot path
            stops = self._stops
            q, qd, a0 = self._integrate(self._q, self._qd, self._accel)
            if stops is not None and stops.violated(q):
                q, qd = stops.enforce(q, qd)
        else:
            if self._friction is not None:
                saved_modes = self._friction.modes.copy()
            q, qd, a0 = self._substeps(self._q, self._qd)
        # q . qd is non-finite if any entry of q or qd is (inf * 0 = nan); one dot instead of
        # two isfinite checks. It also rejects a finite but absurd state with |q . qd| > 1e308.
        if not math.isfinite(q.dot(qd)):
            cell[0] = previous
            if self._friction is not None and saved_modes is not None:
                self._friction.set_modes(saved_modes)
            raise SimDivergedError(
                f"step at t = {self.t} s produced a non-finite state (q = {q.tolist()}, "
                f"qd = {qd.tolist()}); "
                "step discarded — the effort or the time step is too large"
            )
        self._q, self._qd, self._qdd = q, qd, a0
        self._steps += 1
        if self._sensors is not None:
            self._sensors.record(q, qd)
