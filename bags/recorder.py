"""The ``bag_recorder`` node: records topics into a rosbag2 MCAP bag, bytes unchanged.

It subscribes with raw subscriptions (``raw=True``: the CDR bytes as received, never decoded;
the topic's message class of the active backend, rclpy's own on rclpy) and hands each message
with its receive and source timestamps to a ``RecordSink``. Topics
are typed from the ROS graph: named topics are subscribed as soon as they appear; with
``--all`` every topic is, including ones that appear later (checked every 0.2 s), except
those matching ``--exclude``. With ``--use-sim-time``, log times follow ``/clock`` (which is
then always recorded, see ``bags.record_sink``). SIGINT and SIGTERM finish the bag
(summary, footer, ``metadata.yaml``); a SIGKILL loses at most the open chunk
(``--max-chunk-duration``, default 1 s; ``nutshell bag recover``).

Subscription QoS (like rosbag2): keep last 1000; reliable unless a publisher of the topic
offers best effort; transient local if every publisher offers it (so a latched
``/robot_description`` published before the recorder started is recorded), else volatile.
``/clock`` is subscribed with ``clock_qos`` (best effort), as every ROS node does. The
offered QoS written to the bag are the publishers' profiles (from the graph), or the
subscription's when no publisher is known yet.
"""

from __future__ import annotations

import argparse
import re
import sys
import threading
from collections.abc import Callable, Sequence
from typing import Any

from bags.errors import BagError
from bags.metadata import QosProfile
from bags.options import add_record_arguments
from bags.record_sink import CLOCK_TOPIC, RecordSink
from bags.schema import typestore
from bags.writer import BagWriter

# topics published latched in this project (ARCHITECTURE.md): subscribed once a publisher shows
LATCHED_TOPICS = ("/robot_description", "/planned_trajectory", "/tf_static")
RECORD_DEPTH = 1000
DISCOVERY_PERIOD = 0.2  # [s]
POLL_PERIOD = 0.1  # [s]


def _bags_qos(qos: Any) -> QosProfile:
    """A runtime QoSProfile as the bag metadata writes it."""
    from ros_runtime.qos import DurabilityPolicy, HistoryPolicy, ReliabilityPolicy

    history = "keep_all" if qos.history == HistoryPolicy.KEEP_ALL else "keep_last"
    reliability = "best_effort" if qos.reliability == ReliabilityPolicy.BEST_EFFORT else "reliable"
    durability = (
        "transient_local" if qos.durability == DurabilityPolicy.TRANSIENT_LOCAL else "volatile"
    )
    return QosProfile(
        history=history, depth=int(qos.depth), reliability=reliability, durability=durability
    )


def subscription_qos(topic: str, offered: Sequence[Any]) -> Any:
    """The QoS the recorder subscribes ``topic`` with, given the publishers' profiles."""
    from ros_runtime.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy, clock_qos

    if topic == CLOCK_TOPIC:
        return clock_qos
    best_effort = any(q.reliability == ReliabilityPolicy.BEST_EFFORT for q in offered)
    latched = bool(offered) and all(
        q.durability == DurabilityPolicy.TRANSIENT_LOCAL for q in offered
    )
    return QoSProfile(
        depth=RECORD_DEPTH,
        reliability=ReliabilityPolicy.BEST_EFFORT if best_effort else ReliabilityPolicy.RELIABLE,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE,
    )


class BagRecorder:
    """Subscribes topics on ``node`` and feeds them to ``sink``."""

    def __init__(
        self,
        node: Any,
        sink: RecordSink,
        topics: Sequence[str] = (),
        *,
        all_topics: bool = False,
        exclude: str | None = None,
    ) -> None:
        if not topics and not all_topics:
            raise BagError("nothing to record: give topics or --all")
        try:
            self._exclude = re.compile(exclude) if exclude else None
        except re.error as exc:
            raise BagError(f"--exclude {exclude!r} is not a regular expression: {exc}") from exc
        self.node = node
        self.sink = sink
        self.wanted = set(topics)
        if sink.use_sim_time:
            self.wanted.add(CLOCK_TOPIC)
        self.all_topics = all_topics
        self.subscriptions: dict[str, Any] = {}
        self._skipped: set[str] = set()
        self._closed = False
        self.discover()
        # discovery and chunk flushing run on the steady wall clock: with use_sim_time the
        # node clock stands still until the first /clock, and a recorder that waits for it
        # would never subscribe to the topics that start the run
        import ros_runtime as rt

        steady = rt.Clock(clock_type=rt.ClockType.STEADY_TIME)
        self._timers = [
            node.create_timer(DISCOVERY_PERIOD, self.discover, clock=steady),
            node.create_timer(POLL_PERIOD, self.sink.poll, clock=steady),
        ]

    def _want(self, name: str) -> bool:
        if name in self.wanted:
            return True
        if not self.all_topics:
            return False
        return self._exclude is None or not self._exclude.search(name)

    def discover(self) -> None:
        """Subscribe every wanted topic the graph shows and the recorder does not have yet."""
        from ros_runtime import msg

        for name, types in self.node.get_topic_names_and_types():
            if name in self.subscriptions or name in self._skipped or not self._want(name):
                continue
            if len(types) != 1 or types[0] not in typestore().fielddefs:
                self._skipped.add(name)
                self.node.get_logger().warning(
                    f"not recording {name}: type {types} is not one known ROS 2 Jazzy type"
                )
                continue
            msgtype = types[0]
            offered = [p.qos_profile for p in self.node.get_publishers_info_by_topic(name)]
            if name in LATCHED_TOPICS and not offered:
                continue  # wait for its publisher: a latched topic needs its durability
            qos = subscription_qos(name, offered)
            self.sink.add_topic(name, msgtype, [_bags_qos(q) for q in offered or [qos]])
            self.subscriptions[name] = self.node.create_subscription(
                msg.get(msgtype), name, self._callback(name), qos, raw=True
            )
            self.node.get_logger().info(f"recording {name} [{msgtype}]")

    def _callback(self, topic: str) -> Any:
        # the hot path: one call per message, straight into the writer unless on sim time
        sink = self.sink
        if sink.use_sim_time:
            on_message = sink.on_message

            def callback(data: bytes, info: Any) -> None:
                if not self._closed:
                    on_message(topic, data, info["received_timestamp"], info["source_timestamp"])

            return callback
        write = sink.writer.write

        def direct(data: bytes, info: Any) -> None:
            if not self._closed:
                write(topic, data, info["received_timestamp"], info["source_timestamp"])

        return direct

    @property
    def missing(self) -> list[str]:
        """Named topics not seen on the graph (yet)."""
        return sorted(t for t in self.wanted if t not in self.subscriptions)

    def drain(self) -> int:
        """Record what the readers hold already but no callback has taken yet.

        A stop (SIGINT, SIGTERM, ``--duration``) ends the executor between two takes: samples
        that DDS has received (and acknowledged to their reliable writers) would otherwise be
        lost. They are taken here, on either backend (on rclpy the recorder keeps its context
        valid until then, see `record`). Returns how many samples were taken.
        """
        taken = 0
        for sub in self.subscriptions.values():
            take = getattr(sub, "take_and_dispatch", None)
            if take is None:  # rclpy
                from ros_runtime.rclpy_backend import take_and_dispatch

                taken += take_and_dispatch(sub)
                continue
            while (count := take()) > 0:
                taken += count
        return taken

    def close(self) -> None:
        """Drain the readers, finish the bag, then stop subscribing if the node is still alive."""
        if not self._closed:
            self.drain()
        self._closed = True
        self.sink.close()
        if self.node.context.ok():
            for timer in self._timers:
                self.node.destroy_timer(timer)
            for sub in self.subscriptions.values():
                self.node.destroy_subscription(sub)


def build_parser(prog: str = "bag_recorder") -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog=prog, description="record topics into a rosbag2 MCAP bag")
    add_record_arguments(p)
    return p


def _init_for_recording(ros_args: list[str] | None) -> tuple[Any, Callable[[], None]]:
    """``init`` for the recorder; its executor and the function that stops it.

    On rclpy a signal only sets the stop (rclpy's own handler would invalidate the context at
    once, and the samples the readers hold could no longer be taken); the context is shut
    down after the bag is finished."""
    import ros_runtime as rt

    if rt.BACKEND != "rclpy":
        rt.init(args=ros_args)
        executor: Any = rt.SingleThreadedExecutor()

        def shut_down() -> None:
            executor.shutdown(timeout_sec=0.0)

        return executor, shut_down
    from ros_runtime.rclpy_backend import init_deferring_signals

    stopped = threading.Event()
    init_deferring_signals(ros_args, stopped.set)

    class _StoppableExecutor(rt.SingleThreadedExecutor):
        def spin(self) -> None:
            while not stopped.is_set() and rt.ok():
                self.spin_once(timeout_sec=POLL_PERIOD)

    return _StoppableExecutor(), stopped.set


def record(args: argparse.Namespace, ros_args: Sequence[str] | None = None) -> int:
    """Run the recorder until SIGINT/SIGTERM (or ``--duration``); returns the exit code."""
    import ros_runtime as rt
    from ros_runtime.entry import startup_phase

    writer = BagWriter(
        args.output,
        compression=args.compression,
        chunk_size=args.chunk_size,
        max_chunk_duration=args.max_chunk_duration,
        fsync=args.fsync,
    )
    sink = RecordSink(writer, use_sim_time=args.use_sim_time)
    recorder = None
    try:
        # the runtime turns SIGINT / SIGTERM into a shutdown request: the loop ends, we finish
        executor, stop = _init_for_recording(list(ros_args) if ros_args is not None else None)
        with startup_phase():  # a signal meanwhile stops the recorder once it is built
            node = rt.Node("bag_recorder")
            recorder = BagRecorder(
                node, sink, args.topics, all_topics=args.all, exclude=args.exclude
            )
        executor.add_node(node)
        if args.duration is not None:
            node.create_timer(args.duration, stop)
        executor.spin()  # drains every subscription; returns on SIGINT, SIGTERM or shutdown
    except KeyboardInterrupt:
        pass
    except Exception:
        if rt.ok():
            raise
        # rclpy: a signal shut the context down while the recorder was being set up
    finally:
        if recorder is not None:
            recorder.close()
        else:
            sink.close()
        rt.try_shutdown()
    counts = {t.name: t.message_count for t in writer.topics}
    print(f"wrote {writer.path}: {sum(counts.values())} messages")
    for name, count in counts.items():
        print(f"  {name}: {count}")
    for warning in sink.warnings:
        print(f"warning: {warning}", file=sys.stderr)
    if recorder is not None and recorder.missing:
        print(f"warning: never saw {recorder.missing}", file=sys.stderr)
    return 0


def main(args: Sequence[str] | None = None) -> int:
    """Console script ``bag_recorder`` (ROS arguments after ``--ros-args`` go to the runtime)."""
    argv = list(sys.argv[1:] if args is None else args)
    ours = argv[: argv.index("--ros-args")] if "--ros-args" in argv else argv
    try:
        return record(build_parser().parse_args(ours), argv)
    except BagError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
