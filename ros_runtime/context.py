"""Context: ``init`` / ``ok`` / ``shutdown`` and the one DDS participant of a process's nodes.

As in rclpy, ``init(args)`` parses the global ``--ros-args`` (default ``sys.argv``), reads
``ROS_DOMAIN_ID`` and sets up discovery (``ros_runtime.discovery``) before any participant
exists; the participant is created with the first node (rmw_cyclonedds does the same).
``shutdown()`` destroys the context's nodes and deletes every DDS entity; unlike rclpy it is
idempotent (calling it after a signal already shut the context down is fine).
"""

from __future__ import annotations

import sys
import threading
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

from ros_runtime import discovery, log, signals
from ros_runtime.arguments import RosArguments, parse_ros_args
from ros_runtime.errors import NotInitializedError
from ros_runtime.participant import DdsParticipant

if TYPE_CHECKING:
    from ros_runtime.node import Node


class Context:
    """The state shared by the nodes of one ``init()``."""

    def __init__(self) -> None:
        self._lock = threading.RLock()
        self._initialized = False
        self._shutdown_requested = False
        self._dds: DdsParticipant | None = None
        self._nodes: list[Node] = []
        self._on_shutdown: list[Callable[[], Any]] = []
        self.arguments = RosArguments()
        self.domain_id = 0

    def init(self, args: Sequence[str] | None = None, *, domain_id: int | None = None) -> None:
        """Parse the global ROS arguments and prepare discovery."""
        with self._lock:
            if self._initialized and not self._shutdown_requested:
                raise NotInitializedError("init() was already called on this context")
            argv = list(sys.argv if args is None else args)
            self.arguments = parse_ros_args(argv)
            for name, level in self.arguments.log_levels.items():
                if name:
                    log.set_logger_level(name, level)
                else:
                    log.set_default_level(level)
            self.domain_id = discovery.domain_id() if domain_id is None else int(domain_id)
            discovery.configure()
            self._initialized = True
            self._shutdown_requested = False
            self._dds = None
            self._nodes = []
        signals.register(self)

    @property
    def initialized(self) -> bool:
        """Whether ``init()`` has run (the context may have been shut down since)."""
        return self._initialized

    def ok(self) -> bool:
        """Whether the context is initialized and not shut down."""
        return self._initialized and not self._shutdown_requested

    def dds(self) -> DdsParticipant:
        """The context's DDS participant (created on first use).

        Between a shutdown request (a signal) and ``shutdown()`` the participant stays usable,
        so that a callback that was running when SIGINT arrived finishes normally; only a new
        participant is refused then.
        """
        with self._lock:
            if self._dds is not None:  # exists only from first use after init() to shutdown()
                return self._dds
            if not self.ok():
                raise NotInitializedError(
                    "the context is not initialized or already shut down: call init() first"
                )
            if self._dds is None:
                self._dds = DdsParticipant(self.domain_id, self.arguments.enclave or "/")
            return self._dds

    def add_node(self, node: Node) -> None:
        """Track a node (destroyed by shutdown)."""
        with self._lock:
            self._nodes.append(node)

    def remove_node(self, node: Node) -> None:
        """Forget a destroyed node."""
        with self._lock:
            if node in self._nodes:
                self._nodes.remove(node)

    def wake(self) -> None:
        """Wake every executor waiting on this context (thread-safe, signal-safe)."""
        dds = self._dds
        if dds is not None:
            dds.wake()

    def request_shutdown(self) -> None:
        """Mark the context as shutting down and wake executors (safe in a signal handler)."""
        self._shutdown_requested = True
        self.wake()

    def on_shutdown(self, callback: Callable[[], Any]) -> None:
        """Call ``callback()`` when the context shuts down."""
        self._on_shutdown.append(callback)

    def shutdown(self) -> None:
        """Destroy the nodes and delete every DDS entity; idempotent."""
        with self._lock:
            self._shutdown_requested = True
            nodes, self._nodes = list(self._nodes), []
            callbacks, self._on_shutdown = list(self._on_shutdown), []
            dds, self._dds = self._dds, None
        for callback in callbacks:
            callback()
        for node in nodes:
            node.destroy_node()
        if dds is not None:
            dds.close()

    def try_shutdown(self) -> None:
        """rclpy's name for a shutdown that tolerates an already shut down context."""
        self.shutdown()


_default_context = Context()


def get_default_context() -> Context:
    """The context used when none is given."""
    return _default_context


def init(
    args: Sequence[str] | None = None,
    *,
    context: Context | None = None,
    domain_id: int | None = None,
) -> None:
    """Initialize ROS for this process (rclpy.init)."""
    (context or _default_context).init(args, domain_id=domain_id)


def ok(*, context: Context | None = None) -> bool:
    """Whether ROS is initialized and not shut down (rclpy.ok)."""
    return (context or _default_context).ok()


def shutdown(*, context: Context | None = None) -> None:
    """Shut ROS down: destroy nodes, release DDS entities (idempotent)."""
    (context or _default_context).shutdown()


def try_shutdown(*, context: Context | None = None) -> None:
    """Same as ``shutdown`` (rclpy.try_shutdown)."""
    (context or _default_context).shutdown()
