"""The time base of a scenario: wall seconds since the start, or sim seconds from ``/clock``."""

from __future__ import annotations

import threading
import time
from typing import Any, Protocol

from nutshell.launch.errors import LaunchError


class ScenarioClock(Protocol):
    """``now()``: seconds on this clock, or None while it has no time yet."""

    def now(self) -> float | None: ...

    def close(self) -> None: ...


class WallClock:
    """Monotonic wall seconds since construction."""

    def __init__(self) -> None:
        self._start = time.monotonic()

    def now(self) -> float | None:
        return time.monotonic() - self._start

    def close(self) -> None:
        pass


class SimClock:
    """The latest ``/clock`` time [s] (None until the first message), on its own context.

    Subscribes through ``ros_runtime`` with the ROS 2 clock QoS, in a private context and a
    background executor thread, on ``domain_id`` (None: ``ROS_DOMAIN_ID``), of the active
    backend (``ros_runtime.private_context``).
    """

    def __init__(self, domain_id: int | None = None, node_name: str = "nutshell_launch") -> None:
        try:
            import ros_runtime as rt
            from ros_runtime.msg import Clock
            from ros_runtime.private_context import new_context
            from ros_runtime.qos import clock_qos
        except ImportError as exc:  # pragma: no cover - the runtime is part of the project
            raise LaunchError(f"clock: sim needs ros_runtime to read /clock ({exc})") from None
        self._lock = threading.Lock()
        self._latest_ns: int | None = None
        self._closed = threading.Event()
        self._context: Any = new_context(domain_id=domain_id)
        self._node: Any = rt.Node(node_name, context=self._context)
        self._node.create_subscription(Clock, "/clock", self._on_clock, clock_qos)
        self._executor: Any = rt.SingleThreadedExecutor(context=self._context)
        self._executor.add_node(self._node)
        self._thread = threading.Thread(target=self._spin, name="launch-sim-clock", daemon=True)
        self._thread.start()

    def _on_clock(self, msg: Any) -> None:
        stamp = int(msg.clock.sec) * 1_000_000_000 + int(msg.clock.nanosec)
        with self._lock:
            self._latest_ns = stamp

    def _spin(self) -> None:
        while not self._closed.is_set() and self._context.ok():
            self._executor.spin_once(timeout_sec=0.05)

    def now(self) -> float | None:
        with self._lock:
            return None if self._latest_ns is None else self._latest_ns / 1e9

    def close(self) -> None:
        self._closed.set()
        self._thread.join(2.0)
        self._node.destroy_node()
        self._context.try_shutdown()

