"""The rclpy backend: the real rclpy, with the few adaptations that keep node code identical.

- ``Node`` is ``rclpy.node.Node`` whose ``create_publisher`` / ``create_subscription`` also
  accept ``ros_runtime.qos.QoSProfile`` (converted to ``rclpy.qos.QoSProfile``);
- ``spin`` / ``spin_once`` / executors are rclpy's, except that ``spin`` returns (instead of
  raising KeyboardInterrupt / ExternalShutdownException) when a signal shuts ROS down, as on
  the dds backend; ``shutdown`` is ``rclpy.try_shutdown`` (idempotent);
- ``init`` and ``Context.init`` first apply our discovery default (``ros_runtime.discovery``:
  loopback unless ``ROS_AUTOMATIC_DISCOVERY_RANGE`` or ``CYCLONEDDS_URI`` say otherwise), so a
  process is as local on rclpy as on the dds backend; ``Context`` is rclpy's context class.

Only imported when ``NUTSHELL_BACKEND`` resolves to rclpy.
"""

from __future__ import annotations

import signal
from collections.abc import Callable
from typing import Any

import rcl_interfaces.msg  # type: ignore[import-not-found]
import rclpy
import rclpy.clock
import rclpy.context
import rclpy.duration
import rclpy.executors
import rclpy.logging
import rclpy.node
import rclpy.parameter
import rclpy.qos
import rclpy.signals
import rclpy.time
import rclpy.utilities

from ros_runtime import discovery
from ros_runtime import qos as our_qos


def to_rclpy_qos(profile: Any) -> Any:
    """An rclpy QoSProfile for a depth, one of ours, or an rclpy profile (unchanged)."""
    if not isinstance(profile, our_qos.QoSProfile):
        return profile
    from rclpy.duration import Duration

    def duration(value: Any) -> Any:
        return Duration(nanoseconds=value.nanoseconds)

    return rclpy.qos.QoSProfile(
        history=int(profile.history),
        depth=profile.depth,
        reliability=int(profile.reliability),
        durability=int(profile.durability),
        deadline=duration(profile.deadline),
        lifespan=duration(profile.lifespan),
        liveliness=int(profile.liveliness),
        liveliness_lease_duration=duration(profile.liveliness_lease_duration),
        avoid_ros_namespace_conventions=profile.avoid_ros_namespace_conventions,
    )


class Node(rclpy.node.Node):  # type: ignore[misc]
    """rclpy's Node; QoS arguments may be ros_runtime profiles."""

    def create_publisher(self, msg_type: Any, topic: str, qos_profile: Any, **kw: Any) -> Any:
        return super().create_publisher(msg_type, topic, to_rclpy_qos(qos_profile), **kw)

    def create_subscription(
        self, msg_type: Any, topic: str, callback: Any, qos_profile: Any, **kw: Any
    ) -> Any:
        return super().create_subscription(
            msg_type, topic, callback, to_rclpy_qos(qos_profile), **kw
        )


class Context(rclpy.context.Context):  # type: ignore[misc]
    """rclpy's Context whose ``init`` applies our discovery default first."""

    def init(self, args: Any = None, *, domain_id: int | None = None, **kw: Any) -> None:
        discovery.configure()
        super().init(args, domain_id=domain_id, **kw)


def init(
    *, args: Any = None, context: Any = None, domain_id: int | None = None, **kw: Any
) -> None:
    """rclpy.init (signal handlers included) after our discovery default."""
    discovery.configure()
    rclpy.init(args=args, context=context, domain_id=domain_id, **kw)


def init_deferring_signals(args: Any, on_stop: Callable[[], None]) -> None:
    """rclpy.init without rclpy's own signal handlers: SIGINT and SIGTERM (whatever their
    inherited disposition) call ``on_stop()`` instead, so the program stops its executor and
    still has a valid context to finish its work before it shuts down (the recorder takes the
    samples its readers hold; rclpy's handler would invalidate the context at once). A second
    signal raises KeyboardInterrupt, as a second Ctrl-C does."""
    init(args=args, signal_handler_options=rclpy.signals.SignalHandlerOptions.NO)
    received: list[int] = []

    def handler(signum: int, _frame: Any) -> None:
        received.append(signum)
        if len(received) > 1:
            raise KeyboardInterrupt
        on_stop()

    for signum in (signal.SIGINT, signal.SIGTERM):
        signal.signal(signum, handler)


def take_and_dispatch(subscription: Any) -> int:
    """Run ``subscription``'s callback on every sample its reader holds (as rclpy's executor
    takes them); how many there were."""
    taken = 0
    with subscription.handle:
        while (taken_message := subscription.handle.take_message(
            subscription.msg_type, subscription.raw
        )) is not None:
            msg, info = taken_message
            if subscription._callback_type is subscription.CallbackType.MessageOnly:
                subscription.callback(msg)
            else:
                subscription.callback(msg, info)
            taken += 1
    return taken


def _quiet(call: Any, context: Any) -> None:
    """Run ``call`` (a spin); a signal's shutdown ends it quietly.

    rclpy's signal handler shuts the contexts down at once, from its own thread: the callback
    that runs at that moment then fails on the invalid context (``RCLError: ... context is
    invalid``, an invalid wait set). Such an error, raised once the context is no longer ok,
    is the shutdown itself, as on the dds backend, not a failure of the node."""
    try:
        call()
    except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
        pass
    except Exception:
        if context.ok():
            raise


def spin(node: Any, executor: Any = None) -> None:
    """rclpy.spin that returns on SIGINT/SIGTERM."""
    _quiet(lambda: rclpy.spin(node, executor=executor), node.context)


def spin_once(node: Any, *, executor: Any = None, timeout_sec: float | None = None) -> None:
    """rclpy.spin_once."""
    rclpy.spin_once(node, executor=executor, timeout_sec=timeout_sec)


class SingleThreadedExecutor(rclpy.executors.SingleThreadedExecutor):  # type: ignore[misc]
    """rclpy's executor whose ``spin`` returns on SIGINT/SIGTERM."""

    def spin(self) -> None:
        _quiet(super().spin, self.context)


def exports() -> dict[str, Any]:
    """The names ``ros_runtime`` re-exports on this backend."""
    return {
        "init": init,
        "Context": Context,
        "get_default_context": rclpy.utilities.get_default_context,
        "ok": rclpy.ok,
        "shutdown": rclpy.try_shutdown,
        "try_shutdown": rclpy.try_shutdown,
        "spin": spin,
        "spin_once": spin_once,
        "Node": Node,
        "SingleThreadedExecutor": SingleThreadedExecutor,
        "Parameter": rclpy.parameter.Parameter,
        "ParameterDescriptor": rcl_interfaces.msg.ParameterDescriptor,
        "Clock": rclpy.clock.Clock,
        "ClockType": rclpy.clock.ClockType,
        "ROSClock": rclpy.clock.ROSClock,
        "Time": rclpy.time.Time,
        "Duration": rclpy.duration.Duration,
        "get_logger": rclpy.logging.get_logger,
    }
