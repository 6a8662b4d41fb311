"""Executors: run the callbacks of subscriptions and timers of one or several nodes.

``SingleThreadedExecutor`` waits on one DDS WaitSet holding the ReadCondition of every
subscription and the context's guard condition, so a sample wakes it within microseconds; the
wait timeout is the time until the next wall-clock timer. Timers on sim time fire as ``/clock``
messages arrive. Each pass drains every subscription (in batches, round robin) and then runs
the due timers. Exceptions from callbacks propagate out of ``spin`` (as in rclpy).

``spin()`` returns when the context shuts down (``shutdown()``, SIGINT, SIGTERM), and at once
if that happened before it was called; spinning a never initialized context raises.
"""

from __future__ import annotations

import time
from typing import TYPE_CHECKING, Any

from ros_runtime import signals
from ros_runtime.errors import NotInitializedError
from ros_runtime.subscription import TAKE_BATCH

if TYPE_CHECKING:
    from ros_runtime.context import Context
    from ros_runtime.node import Node
    from ros_runtime.participant import DdsParticipant

# Longest single wait [ns]: bounds the delay of a signal when the wake-up socket is unavailable.
MAX_WAIT_NS = 200_000_000


class SingleThreadedExecutor:
    """Runs all callbacks of its nodes in the calling thread."""

    def __init__(self, *, context: Context | None = None) -> None:
        from ros_runtime.context import get_default_context

        self.context = context or get_default_context()
        self._nodes: list[Node] = []
        self._waitset: Any = None
        self._waitset_owner: DdsParticipant | None = None
        self._attached: set[int] = set()
        self._attached_entities: list[Any] = []
        self._synced: tuple[int, int, int] = (-1, -1, -1)
        self._is_shutdown = False

    # --- nodes --------------------------------------------------------------------------------

    def add_node(self, node: Node) -> bool:
        """Add a node (of this executor's context); returns False if it was already there."""
        if node in self._nodes:
            return False
        if node.context is not self.context:
            self.context = node.context
        self._nodes.append(node)
        self.context.wake()
        return True

    def remove_node(self, node: Node) -> None:
        """Stop serving a node."""
        if node in self._nodes:
            self._nodes.remove(node)

    def get_nodes(self) -> list[Node]:
        """The nodes of this executor."""
        return list(self._nodes)

    def shutdown(self, timeout_sec: float | None = None) -> bool:
        """Stop spinning (the nodes stay alive)."""
        self._is_shutdown = True
        self.context.wake()
        return True

    # --- waiting ------------------------------------------------------------------------------

    def _live_nodes(self) -> list[Node]:
        return [n for n in self._nodes if not n._destroyed]

    def _sync_waitset(self, dds: DdsParticipant) -> Any:
        key = (dds.generation, len(self._nodes), sum(map(id, self._nodes)))
        if self._waitset is not None and self._waitset_owner is dds and key == self._synced:
            return self._waitset
        self._synced = key
        if self._waitset is None or self._waitset_owner is not dds:
            self._waitset = dds.create_waitset()
            self._waitset_owner = dds
            self._attached = set()
            self._attached_entities = []
            self._waitset.attach(dds.guard)
        wanted = [s.condition for n in self._live_nodes() for s in n.subscriptions]
        ids = {id(c) for c in wanted}
        if ids != self._attached:
            for entity in self._attached_entities:
                if id(entity) not in ids:
                    try:
                        self._waitset.detach(entity)
                    except Exception:
                        self._waitset.attached = [
                            a for a in self._waitset.attached if a[0] is not entity
                        ]
            for condition in wanted:
                if id(condition) not in self._attached:
                    self._waitset.attach(condition)
            self._attached = ids
            self._attached_entities = wanted
        return self._waitset

    def _timeout_ns(self, limit_ns: int | None) -> int:
        timeout = MAX_WAIT_NS if limit_ns is None else min(limit_ns, MAX_WAIT_NS)
        for node in self._live_nodes():
            for timer in node.timers:
                if timer.follows_sim_time:
                    continue
                remaining = timer.time_until_next_call()
                if remaining is not None and remaining < timeout:
                    timeout = remaining
        return max(timeout, 0)

    def _wait(self, limit_ns: int | None) -> None:
        try:
            dds = self.context.dds()
            waitset = self._sync_waitset(dds)
            timeout = self._timeout_ns(limit_ns)
            if timeout > 0:
                waitset.wait(timeout)
            dds.guard.take()
        except Exception:
            if self._running():
                raise
            # shut down from another thread while waiting: the entities are gone, just stop

    # --- running callbacks --------------------------------------------------------------------

    def _run_ready(self, budget: int | None = None) -> int:
        """Drain subscriptions and run due timers; returns how many items were handled."""
        handled = 0
        for node in self._live_nodes():
            for subscription in list(node.subscriptions):
                if not self._running():  # a signal or shutdown(): run no further callback
                    return handled
                while True:
                    taken = subscription.take_and_dispatch(TAKE_BATCH)
                    handled += taken
                    # a short batch drained the reader: no empty take to find that out
                    if taken < TAKE_BATCH or (budget is not None and handled >= budget):
                        break
                if budget is not None and handled >= budget:
                    return handled
        for node in self._live_nodes():
            for timer in list(node.timers):
                if not self._running():
                    return handled
                if timer.is_ready():
                    timer.call()
                    handled += 1
                    if budget is not None and handled >= budget:
                        return handled
        return handled

    def _running(self) -> bool:
        return self.context.ok() and not self._is_shutdown

    def _check_context(self, what: str) -> bool:
        """True if spinning makes sense; False after a shutdown; raises if never initialized."""
        if self.context.ok():
            return True
        if self.context.initialized:
            return False  # shut down (shutdown(), SIGINT, SIGTERM): nothing left to do
        raise NotInitializedError(f"{what}: the context is not initialized (call init() first)")

    def spin_once(self, timeout_sec: float | None = None) -> None:
        """Wait up to ``timeout_sec`` (None: until work arrives) and run what is ready."""
        if not self._check_context("spin_once()"):
            return
        with signals.spinning():
            if self._run_ready(budget=1):
                return
            deadline = None if timeout_sec is None else time.monotonic() + max(timeout_sec, 0.0)
            while self._running():
                remaining = None if deadline is None else int((deadline - time.monotonic()) * 1e9)
                if remaining is not None and remaining <= 0:
                    self._run_ready(budget=1)
                    return
                self._wait(remaining)
                if self._run_ready(budget=1):
                    return

    def spin(self) -> None:
        """Run callbacks until the context shuts down or ``shutdown()`` is called."""
        if not self._check_context("spin()"):
            return
        self._is_shutdown = False
        with signals.spinning():
            while self._running():
                if not self._run_ready():
                    self._wait(None)

    def spin_until(
        self, predicate: Any, timeout_sec: float | None = None, poll_sec: float = 0.02
    ) -> bool:
        """Spin until ``predicate()`` is true (True) or the timeout passes (False).

        The predicate is checked after every callback and at least every ``poll_sec`` [s]
        (it may depend on things that run no callback, like discovery).
        """
        deadline = None if timeout_sec is None else time.monotonic() + timeout_sec
        while self.context.ok():
            if predicate():
                return True
            if deadline is not None and time.monotonic() >= deadline:
                return False
            remaining = poll_sec if deadline is None else deadline - time.monotonic()
            self.spin_once(timeout_sec=max(min(remaining, poll_sec), 0.0))
        return bool(predicate())


def spin(node: Node, executor: SingleThreadedExecutor | None = None) -> None:
    """Spin one node until shutdown (rclpy.spin)."""
    executor = executor or SingleThreadedExecutor(context=node.context)
    added = executor.add_node(node)
    try:
        executor.spin()
    finally:
        if added:
            executor.remove_node(node)


def spin_once(
    node: Node, *, executor: SingleThreadedExecutor | None = None, timeout_sec: float | None = None
) -> None:
    """Run at most one ready callback of ``node`` (rclpy.spin_once)."""
    executor = executor or _executor_for(node)
    executor.add_node(node)
    executor.spin_once(timeout_sec=timeout_sec)


_executors: dict[int, SingleThreadedExecutor] = {}


def _executor_for(node: Node) -> SingleThreadedExecutor:
    executor = _executors.get(id(node))
    if executor is None or executor.context is not node.context or node not in executor._nodes:
        executor = SingleThreadedExecutor(context=node.context)
        _executors.clear()
        _executors[id(node)] = executor
    return executor
