"""The executor: several nodes in one process, timers, spin_once timeouts, shutdown."""

from __future__ import annotations

import itertools
import time
from typing import Any

import pytest

from ros_runtime import msg as m
from ros_runtime.executors import SingleThreadedExecutor
from ros_runtime.node import Node


@pytest.mark.dds
@pytest.mark.timeout(60)
def test_two_nodes_in_one_executor_talk_until_shutdown(context: Any) -> None:
    talker = Node("talker", context=context)
    listener = Node("listener", context=context)
    pub = talker.create_publisher(m.String, "/chat", 10)
    heard: list[str] = []

    def on_message(msg: object) -> None:
        heard.append(msg.data)  # type: ignore[attr-defined]
        if len(heard) == 5:
            context.shutdown()

    listener.create_subscription(m.String, "/chat", on_message, 10)
    count = [0]

    def tick() -> None:
        if pub.get_subscription_count():
            count[0] += 1
            pub.publish(m.String(data=f"n{count[0]}"))

    talker.create_timer(0.01, tick)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(talker)
    executor.add_node(listener)
    start = time.monotonic()
    executor.spin()  # returns when the callback shuts the context down
    assert heard == [f"n{i}" for i in range(1, 6)]
    assert time.monotonic() - start < 10


@pytest.mark.dds
@pytest.mark.timeout(60)
def test_spin_once_waits_at_most_the_timeout(context: Any) -> None:
    node = Node("idle", context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    start = time.monotonic()
    executor.spin_once(timeout_sec=0.2)
    elapsed = time.monotonic() - start
    assert 0.15 <= elapsed < 2.0


@pytest.mark.dds
@pytest.mark.timeout(60)
def test_timer_period_is_kept_on_wall_time(context: Any) -> None:
    node = Node("metronome", context=context)
    stamps: list[float] = []
    node.create_timer(0.02, lambda: stamps.append(time.monotonic()))
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    executor.spin_until(lambda: len(stamps) >= 11, timeout_sec=5)
    periods = [b - a for a, b in itertools.pairwise(stamps)]
    assert len(periods) >= 10
    assert 0.015 < sum(periods) / len(periods) < 0.03


@pytest.mark.dds
@pytest.mark.timeout(60)
def test_spin_after_shutdown_returns_and_before_init_raises(ros_domain_id: int) -> None:
    from ros_runtime.context import Context
    from ros_runtime.errors import NotInitializedError

    ctx = Context()
    with pytest.raises(NotInitializedError, match="call init"):
        SingleThreadedExecutor(context=ctx).spin()
    ctx.init([], domain_id=ros_domain_id)
    node = Node("late_spinner", context=ctx)
    executor = SingleThreadedExecutor(context=ctx)
    executor.add_node(node)
    ctx.request_shutdown()  # what SIGTERM does before the node reached spin()
    start = time.monotonic()
    executor.spin()
    executor.spin_once(timeout_sec=5.0)
    assert time.monotonic() - start < 1.0
    ctx.shutdown()


@pytest.mark.dds
@pytest.mark.timeout(60)
def test_a_signal_during_a_callback_lets_it_finish_and_runs_no_further_callback(
    context: Any,
) -> None:
    # SIGINT marks the context as shutting down between two bytecodes, possibly inside a
    # callback: that callback must still reach the graph (the recorder's discovery timer once
    # died here), and the executor must return without running the next due timer
    node = Node("interrupted", context=context)
    seen: list[Any] = []

    def first() -> None:
        context.request_shutdown()  # what the SIGINT handler does
        seen.append(node.get_topic_names_and_types())

    timers = [
        node.create_timer(0.001, first),
        node.create_timer(0.001, lambda: seen.append("second ran")),
    ]
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    deadline = time.monotonic() + 5.0
    while not all(t.is_ready() for t in timers):  # both due before spinning starts
        assert time.monotonic() < deadline
    executor.spin()
    assert len(seen) == 1 and isinstance(seen[0], list)
    from ros_runtime.errors import NotInitializedError

    context.shutdown()
    with pytest.raises(NotInitializedError, match="not initialized or already shut down"):
        context.dds()
