"""sim_node: the forward-dynamics simulator on ROS topics (thin wiring, see LOCKSTEP.md).

    sim_node --ros-args -p robot:=arm7 -p dt:=0.001 -p integrator:=rk4
    python -m sim_node.node --ros-args -p lockstep:=false -p real_time_factor:=1.0

Publishes /clock (rosgraph_msgs/Clock, t_k), then /joint_states (sensor_msgs/JointState:
position [rad|m] and velocity, noisy / delayed as configured, effort = the effort applied
over the last step [N m|N]), stamped t_k = k * dt_ns; /tf (tf2_msgs/TFMessage: every link
in the world frame from FK of the true positions, with the states of k = 0, P, 2P, ..., the
period P being ``tf_every`` published states: tf_every steps in lockstep, also while t_0 is
re-published, tf_every * publish_every steps in free running);
/robot_description (std_msgs/String, the URDF, latched). Subscribes /effort_command
(sensor_msgs/JointState: name + effort, matched by joint name, sim_node.command).

- lockstep (default): sim_node.lockstep decides; each valid command stamped t_k is
  integrated at once in the subscription callback and t_{k+1} is published (no polling).
  A wall timer re-publishes t_0 every 0.1 s until the first command, and steps with zero
  effort when a command is ``command_timeout`` late (logged once per outage).
- free running (lockstep:=false): a wall timer steps at ``real_time_factor``
  (sim_node.free_running), holding the latest command; zero effort once it is older than
  ``command_timeout`` (logged once); /clock + /joint_states every ``publish_every`` steps.
- A bad command (wrong sizes, unknown / missing / repeated joint, non-finite effort, bad
  stamp) is rejected with one log line naming the joint and the value; the simulator never
  integrates it. A step the Simulator refuses is logged and replaced by a zero-effort step.
- ``duration`` > 0: after the state at t >= duration is published, the node exits 0.
- Parameters: sim_node.settings.DEFAULTS (and the runtime's use_sim_time).
"""

from __future__ import annotations

import sys
import time
from array import array
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

import ros_runtime as rt
from ros_runtime.entry import declare_parameter_values, run_node, set_up_or_refuse
from ros_runtime.log import RepeatFilter
from ros_runtime.msg import Clock, JointState, String, TFMessage, TransformStamped
from ros_runtime.qos import QoSProfile, latched_qos
from sim_node.command import CommandError, EffortCommandMatcher, stamp_to_ns
from sim_node.errors import SimConfigError, SimError
from sim_node.free_running import CommandHold, FreeRunningEvent, RealTimePacer
from sim_node.lockstep import Action, Decision, Lockstep, LockstepEvent, split_ns
from sim_node.settings import DEFAULTS, SimSettings
from sim_node.tf_frames import LinkFrames

__all__ = ["SimNode", "main"]

CLOCK_TOPIC = "/clock"
STATE_TOPIC = "/joint_states"
TF_TOPIC = "/tf"
DESCRIPTION_TOPIC = "/robot_description"
COMMAND_TOPIC = "/effort_command"
QOS_DEPTH = 10
LOG_REPEAT_WINDOW_NS = 1_000_000_000
FINAL_ACK_TIMEOUT_S = 2.0  # [s] wall: wait for readers to acknowledge the last state
POLL_PERIOD_RANGE = (0.001, 0.02)  # [s] wall period of the lockstep timeout timer
FREE_RUN_PERIOD_RANGE = (0.0002, 0.01)  # [s] wall period of the free-running step timer


class SimNode(rt.Node):
    """The simulator node (parameters and topics in the module docstring)."""

    def __init__(self, **node_options: Any) -> None:
        super().__init__("sim_node", **node_options)
        self.finished = False
        self.on_finished: Callable[[], Any] | None = None  # main() stops the executor
        set_up_or_refuse(self, self._setup, (SimError, ValueError, OSError), SimConfigError)

    # --- set-up ---------------------------------------------------------------------------------

    def _setup(self) -> None:
        import robot_model  # heavy (pinocchio)

        values = declare_parameter_values(self, DEFAULTS)
        s = self.settings = SimSettings.from_values(values)
        robot = robot_model.load(s.robot)
        self.sim = s.build_simulator(robot)
        self._names = list(self.sim.joint_names)
        self._matcher = EffortCommandMatcher(self.sim.joint_names)
        self._frames = LinkFrames(robot)
        self._rejects = RepeatFilter(LOG_REPEAT_WINDOW_NS)
        self._step_errors = RepeatFilter(LOG_REPEAT_WINDOW_NS)
        self._zero = np.zeros(len(self._names))
        self._dt_ns = s.dt_ns
        self._k = 0  # index of the state last published (free running)
        # /tf with the states of k = 0, P, 2P, ... (P = tf_every published states)
        self._tf_period = s.tf_every * (1 if s.lockstep else s.publish_every)

        reliable = QoSProfile(depth=QOS_DEPTH)
        self._clock_pub = self.create_publisher(Clock, CLOCK_TOPIC, reliable)
        self._state_pub = self.create_publisher(JointState, STATE_TOPIC, reliable)
        self._tf_pub = self.create_publisher(TFMessage, TF_TOPIC, reliable)
        self._description_pub = self.create_publisher(String, DESCRIPTION_TOPIC, latched_qos)
        self._clock_msg = Clock()
        self._state_msg = JointState(name=list(self._names))
        self._tf_msg = TFMessage(
            transforms=[
                TransformStamped(child_frame_id=child) for child in self._frames.child_frames
            ]
        )
        for transform in self._tf_msg.transforms:
            transform.header.frame_id = self._frames.world_frame

        wall: Any = rt.Clock(clock_type=rt.ClockType.STEADY_TIME)
        self._lockstep: Lockstep | None = None
        self._hold: CommandHold | None = None
        self._pacer: RealTimePacer | None = None
        timeout_ns = round(s.command_timeout * 1e9)
        if s.lockstep:
            self._lockstep = Lockstep(len(self._names), s.dt_ns, timeout_ns, s.duration_ns)
            period = min(s.command_timeout, 0.1) / 10.0
            period = min(max(period, POLL_PERIOD_RANGE[0]), POLL_PERIOD_RANGE[1])
            self._timer = self.create_timer(period, self._on_poll, clock=wall)
        else:
            self._hold = CommandHold(len(self._names), timeout_ns)
            period = s.dt / s.real_time_factor
            period = min(max(period, FREE_RUN_PERIOD_RANGE[0]), FREE_RUN_PERIOD_RANGE[1])
            self._timer = self.create_timer(period, self._on_tick, clock=wall)
        self.create_subscription(JointState, COMMAND_TOPIC, self._on_command, QOS_DEPTH)
        self._waiting_for: int | None = (
            s.wait_for_subscribers if s.lockstep and s.wait_for_subscribers > 0 else None
        )
        self._waiting_logged = False

        self._description_pub.publish(String(data=robot.urdf))
        self._publish_state(0)
        if self._lockstep is not None:
            self._lockstep.begin(time.monotonic_ns())
        mode = (
            "lockstep: waiting for /effort_command stamped t_0"
            if s.lockstep
            else f"free running at {s.real_time_factor:g}x real time"
        )
        friction = "friction" if s.friction() is not None else "no friction"
        self.get_logger().info(
            f"robot '{robot.name}' ({len(self._names)} joints), {s.integrator} dt = {s.dt:g} s "
            f"x{s.substeps} substeps, {friction}, noise_std = {s.noise_std}, "
            f"delay_steps = {s.delay_steps}, payload {s.payload_mass:g} kg; {mode}"
        )

    # --- publishing -----------------------------------------------------------------------------

    def _publish_state(self, k: int) -> None:
        """/clock(t_k), /joint_states(t_k), and /tf(t_k) when k is a multiple of the tf period."""
        sec, nanosec = split_ns(k * self._dt_ns)
        # the state is filled in before /clock goes out: the two samples then leave (and
        # reach the readers) close together, which saves the readers a wake-up per step
        state = self._state_msg
        stamp = state.header.stamp
        stamp.sec, stamp.nanosec = sec, nanosec
        sim = self.sim
        q, qd = sim.measure()
        # array.array('d'): what both backends' float64[] fields take without a copy loop
        state.position = array("d", q.tobytes())
        state.velocity = array("d", qd.tobytes())
        state.effort = array("d", sim.applied_effort.tobytes())
        clock = self._clock_msg
        clock.clock.sec, clock.clock.nanosec = sec, nanosec
        self._clock_pub.publish(clock)
        self._state_pub.publish(state)
        if k % self._tf_period == 0:
            self._publish_tf(sec, nanosec)

    def _publish_tf(self, sec: int, nanosec: int) -> None:
        poses = self._frames.poses(self.sim.q)  # the true positions
        for transform, pose in zip(self._tf_msg.transforms, poses.tolist(), strict=True):
            stamp = transform.header.stamp
            stamp.sec, stamp.nanosec = sec, nanosec
            t, r = transform.transform.translation, transform.transform.rotation
            t.x, t.y, t.z, r.x, r.y, r.z, r.w = pose
        self._tf_pub.publish(self._tf_msg)

    # --- commands -------------------------------------------------------------------------------

    def _on_command(self, msg: Any) -> None:
        now = time.monotonic_ns()
        try:
            stamp = stamp_to_ns(msg.header.stamp.sec, msg.header.stamp.nanosec)
            effort = self._matcher.match(msg.name, msg.effort)
        except CommandError as exc:
            line = self._rejects.admit(f"{COMMAND_TOPIC} rejected: {exc}", now)
            if line is not None:
                self.get_logger().warning(line)
            return
        if self._lockstep is not None:
            if not self._subscribers_ready():
                return  # t_0 keeps being re-published until everyone listens
            self._apply(self._lockstep.on_command(stamp, effort, now))
        elif self._hold is not None:
            self._report_free(self._hold.update(effort, now))

    def _subscribers_ready(self) -> bool:
        """Whether /joint_states has its ``wait_for_subscribers`` subscribers (lockstep start).

        Checked until the first step: a command before that is not applied. When the count is
        reached, t_0 goes out once more, so the subscribers that matched last have it too.
        """
        if self._waiting_for is None:
            return True
        have = self._state_pub.get_subscription_count()
        if have < self._waiting_for:
            if not self._waiting_logged:
                self._waiting_logged = True
                self.get_logger().info(
                    f"lockstep: waiting for {self._waiting_for} subscribers of /joint_states "
                    f"(have {have}) before the first step"
                )
            return False
        self._waiting_for = None
        self.get_logger().info(f"lockstep: /joint_states has {have} subscribers")
        self._publish_state(0)
        return False  # this command may predate the late subscribers: answer the new t_0

    def _integrate(self, effort: Any) -> None:
        """One step with ``effort``; if the Simulator refuses it, log and step with zero."""
        try:
            self.sim.step(effort)
            return
        except SimError as exc:
            line = self._step_errors.admit(
                f"step refused, zero effort instead: {exc}", time.monotonic_ns()
            )
            if line is not None:
                self.get_logger().error(line)
        try:
            self.sim.step(self._zero)
        except SimError as exc:  # the state stays as it was; time goes on
            self.get_logger().error(f"zero-effort step refused too, state held: {exc}")

    # --- lockstep -------------------------------------------------------------------------------

    def _on_poll(self) -> None:
        if self._lockstep is not None:
            self._apply(self._lockstep.poll(time.monotonic_ns()))

    def _apply(self, decision: Decision) -> None:
        lockstep = self._lockstep
        if lockstep is None:
            return
        for event in decision.events:
            self._report_lockstep(event, decision)
        if decision.action is Action.STEP:
            self._integrate(decision.effort)
            self._publish_state(lockstep.k)
            if lockstep.finished:
                self._finish(lockstep.t_ns)
        elif decision.action is Action.REPUBLISH:
            self._publish_state(lockstep.k)

    def _report_lockstep(self, event: LockstepEvent, decision: Decision) -> None:
        log = self.get_logger()
        t = decision.stamp_ns
        timeout = self.settings.command_timeout
        if event is LockstepEvent.STARTED:
            log.info(f"first {COMMAND_TOPIC} (t = 0): lockstep running")
        elif event is LockstepEvent.TIMED_OUT:
            log.warning(
                f"no {COMMAND_TOPIC} stamped t = {t} ns within command_timeout = {timeout:g} s: "
                "stepping with zero effort until a command arrives"
            )
        elif event is LockstepEvent.RESUMED:
            log.info(f"{COMMAND_TOPIC} stamped t = {t} ns on time again: lockstep resumed")
        elif event is LockstepEvent.FUTURE_COMMAND:
            log.warning(
                f"{COMMAND_TOPIC} stamped t = {t} ns is ahead of the simulation "
                f"(t = {self._lockstep.t_ns if self._lockstep else 0} ns): ignored "
                "(another simulator on this domain?)"
            )

    # --- free running ---------------------------------------------------------------------------

    def _on_tick(self) -> None:
        hold = self._hold
        if hold is None or self.finished:
            return
        now = time.monotonic_ns()
        pacer = self._pacer
        if pacer is None:  # the clock starts with the first tick, not at the (slow) set-up
            s = self.settings
            pacer = self._pacer = RealTimePacer(s.dt_ns, s.real_time_factor, now)
        count, event = pacer.due(now)
        self._report_free(event)
        every = self.settings.publish_every
        end_ns = self.settings.duration_ns
        for _ in range(count):
            effort, expired = hold.effort(now)
            self._report_free(expired)
            self._integrate(effort)
            self._k += 1
            if self._k % every == 0:
                self._publish_state(self._k)
            if end_ns > 0 and self._k * self._dt_ns >= end_ns:
                if self._k % every != 0:
                    self._publish_state(self._k)
                self._finish(self._k * self._dt_ns)
                return

    def _report_free(self, event: FreeRunningEvent | None) -> None:
        if event is None:
            return
        log = self.get_logger()
        if event is FreeRunningEvent.TIMED_OUT:
            log.warning(
                f"last {COMMAND_TOPIC} older than command_timeout = "
                f"{self.settings.command_timeout:g} s: zero effort until a fresh command"
            )
        elif event is FreeRunningEvent.RESUMED:
            log.info(f"fresh {COMMAND_TOPIC}: holding the latest command again")
        elif event is FreeRunningEvent.FELL_BEHIND:
            log.warning(
                f"cannot keep real_time_factor = {self.settings.real_time_factor:g} "
                "(machine too slow): running slower"
            )

    # --- end ------------------------------------------------------------------------------------

    def _finish(self, t_ns: int) -> None:
        """duration reached: let readers acknowledge the last state, then stop spinning."""
        self.finished = True
        self._timer.cancel()
        publishers: tuple[Any, ...] = (self._clock_pub, self._state_pub)
        for publisher in publishers:
            publisher.wait_for_all_acked(rt.Duration(seconds=FINAL_ACK_TIMEOUT_S))
        self.get_logger().info(
            f"duration = {self.settings.duration:g} s reached (t = {t_ns} ns): stopping"
        )
        if self.on_finished is not None:
            self.on_finished()


def _spin_until_finished(node: SimNode) -> None:
    """Spin until SIGINT/SIGTERM or until the node has run its ``duration``."""
    executor = rt.SingleThreadedExecutor()
    executor.add_node(node)
    node.on_finished = lambda: executor.shutdown(timeout_sec=0.0)
    if not node.finished:
        executor.spin()


def main(args: Sequence[str] | None = None) -> int:
    """Console script `sim_node` (ROS arguments after --ros-args); exit 0 on SIGINT/SIGTERM."""
    return run_node(SimNode, args, startup_errors=(SimConfigError,), spin=_spin_until_finished)


if __name__ == "__main__":
    sys.exit(main())
