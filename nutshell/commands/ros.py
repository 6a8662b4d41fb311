"""`nutshell node ...` and `nutshell topic ...`: ROS 2 graph introspection, modelled on `ros2`.

These talk DDS directly through ros_runtime's dds backend (whatever ``NUTSHELL_BACKEND`` says),
so they see any ROS 2 participant of the domain, ours or not (``ROS_DOMAIN_ID``, loopback by
default, see ros_runtime.discovery):

- ``node list [-a]``: fully qualified node names (names starting with ``_`` only with ``-a``);
- ``topic list [-t]``: topics, with their types with ``-t``;
- ``topic info [-v] TOPIC``: type and endpoint counts; ``-v`` lists every endpoint with node,
  type hash, GID and QoS, as ``ros2 topic info -v``;
- ``topic echo TOPIC [--once] [--json]``: decoded messages as YAML documents (or one JSON
  object per line); the QoS adapts to the publishers as ``ros2 topic echo`` does;
- ``topic hz TOPIC``: the receive rate, printed every second;
- ``topic pub TOPIC TYPE 'YAML' [--rate HZ] [--times N | --once] [-w N]``: like ``ros2 topic
  pub``, ``--once`` / ``--times`` first wait for ``-w`` (default 1) matching subscriptions.

The graph needs a moment to arrive: listings wait until it has been stable for 0.3 s (at most
``--spin-time`` seconds).
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
import os
import sys
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

SPIN_TIME_S = 2.0
STABLE_S = 0.3


def register(sub: Any) -> None:
    """Add the ``node`` and ``topic`` groups to the CLI."""
    node = sub.add_parser("node", help="ROS 2 nodes on the domain (like `ros2 node`)")
    node_sub = node.add_subparsers(dest="node_command", metavar="COMMAND")
    node_sub.required = True
    p = node_sub.add_parser("list", help="list the nodes of the domain")
    p.add_argument("-a", "--all", action="store_true", help="also hidden nodes (names '_...')")
    _spin_time(p)
    p.set_defaults(func=_node_list)

    topic = sub.add_parser("topic", help="ROS 2 topics on the domain (like `ros2 topic`)")
    topic_sub = topic.add_subparsers(dest="topic_command", metavar="COMMAND")
    topic_sub.required = True

    p = topic_sub.add_parser("list", help="list the topics of the domain")
    p.add_argument("-t", "--show-types", action="store_true", help="also show the types")
    _spin_time(p)
    p.set_defaults(func=_topic_list)

    p = topic_sub.add_parser("info", help="type, publishers and subscriptions of a topic")
    p.add_argument("topic")
    p.add_argument("-v", "--verbose", action="store_true", help="every endpoint with its QoS")
    _spin_time(p)
    p.set_defaults(func=_topic_info)

    p = topic_sub.add_parser("echo", help="print the messages of a topic")
    p.add_argument("topic")
    p.add_argument("type", nargs="?", help="message type (default: the one on the graph)")
    p.add_argument("--once", action="store_true", help="exit after the first message")
    p.add_argument("--json", action="store_true", help="one JSON object per message and line")
    p.add_argument("--timeout", type=float, default=None, help="give up after SEC seconds")
    _qos_options(p)
    p.set_defaults(func=_topic_echo)

    p = topic_sub.add_parser("hz", help="print the receive rate of a topic")
    p.add_argument("topic")
    p.add_argument("--window", type=int, default=10000, help="samples in the statistics")
    p.add_argument("--duration", type=float, default=None, help="stop after SEC seconds")
    p.set_defaults(func=_topic_hz)

    p = topic_sub.add_parser("pub", help="publish a message given as YAML")
    p.add_argument("topic")
    p.add_argument("type", help="message type, e.g. std_msgs/msg/String")
    p.add_argument("values", nargs="?", default="{}", help="the message as YAML")
    p.add_argument("-r", "--rate", type=float, default=1.0, help="publishing rate [Hz]")
    count = p.add_mutually_exclusive_group()
    count.add_argument("-1", "--once", action="store_true", help="publish once and exit")
    count.add_argument("-t", "--times", type=int, default=0, help="publish N times and exit")
    p.add_argument(
        "-w",
        "--wait-matching-subscriptions",
        type=int,
        default=None,
        help="wait for N matching subscriptions first (default 1 with --once/--times, else 0)",
    )
    p.add_argument("--keep-alive", type=float, default=0.1, help="stay SEC s after the last")
    _qos_options(p)
    p.set_defaults(func=_topic_pub)


def _spin_time(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--spin-time",
        type=float,
        default=SPIN_TIME_S,
        help=f"longest wait for discovery [s] (default {SPIN_TIME_S})",
    )


def _qos_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--qos-reliability", choices=["reliable", "best_effort"], default=None)
    parser.add_argument("--qos-durability", choices=["volatile", "transient_local"], default=None)
    parser.add_argument("--qos-depth", type=int, default=10)


class _Session:
    """A context with one hidden node, an executor, and graph helpers."""

    def __init__(self, ctx: Any, node: Any, executor: Any) -> None:
        self.ctx, self.node, self.executor = ctx, node, executor

    def spin_until(self, predicate: Callable[[], bool], timeout: float | None) -> bool:
        return bool(self.executor.spin_until(predicate, timeout_sec=timeout, poll_sec=0.05))

    def settle(self, spin_time: float) -> None:
        """Spin until the graph has not changed for STABLE_S (at most ``spin_time`` [s])."""
        graph = self.ctx.dds().graph
        start = time.monotonic()
        last: Any = None
        since = start
        while time.monotonic() - start < spin_time and self.ctx.ok():
            graph.refresh()
            state = (
                frozenset(graph._participants),
                frozenset(graph._publications),
                frozenset(graph._subscriptions),
                tuple(sorted((k, len(v)) for k, v in graph._remote_nodes.items())),
            )
            now = time.monotonic()
            if state != last:
                last, since = state, now
            elif now - since >= STABLE_S and now - start >= STABLE_S:
                return
            self.executor.spin_once(timeout_sec=0.05)


@contextmanager
def _session() -> Iterator[_Session]:
    from ros_runtime.context import Context
    from ros_runtime.executors import SingleThreadedExecutor
    from ros_runtime.node import Node

    ctx = Context()
    ctx.init([])
    try:
        node = Node(f"_nutshell_cli_{os.getpid()}", context=ctx)
        executor = SingleThreadedExecutor(context=ctx)
        executor.add_node(node)
        yield _Session(ctx, node, executor)
    finally:
        ctx.shutdown()


def _error(text: str) -> int:
    print(f"nutshell: {text}", file=sys.stderr)
    return 1


# --- node / topic listings ----------------------------------------------------------------


def _node_list(args: argparse.Namespace) -> int:
    with _session() as s:
        s.settle(args.spin_time)
        own = s.node.get_fully_qualified_name()
        names = sorted(
            f"{ns.rstrip('/')}/{name}"
            for name, ns in s.node.get_node_names_and_namespaces()
            if (args.all or not name.startswith("_")) and f"{ns.rstrip('/')}/{name}" != own
        )
    for name in names:
        print(name)
    return 0


def _topic_list(args: argparse.Namespace) -> int:
    with _session() as s:
        s.settle(args.spin_time)
        topics = s.node.get_topic_names_and_types()
    for name, types in topics:
        print(f"{name} [{', '.join(types)}]" if args.show_types else name)
    return 0


def _duration_text(ns: int) -> str:
    from ros_runtime.qos import INFINITE_NS

    return "Infinite" if ns >= INFINITE_NS else f"{ns} nanoseconds"


def _endpoint_text(info: Any) -> list[str]:
    q = info.qos_profile
    history = q.history.name
    depth = f"KEEP_LAST ({q.depth})" if history == "KEEP_LAST" else history
    return [
        f"Node name: {info.node_name}",
        f"Node namespace: {info.node_namespace}",
        f"Topic type: {info.topic_type}",
        f"Topic type hash: {info.topic_type_hash or 'INVALID'}",
        f"Endpoint type: {info.endpoint_type}",
        f"GID: {'.'.join(f'{b:02x}' for b in info.gid)}",
        "QoS profile:",
        f"  Reliability: {q.reliability.name}",
        f"  History (Depth): {depth}",
        f"  Durability: {q.durability.name}",
        f"  Lifespan: {_duration_text(q.lifespan.nanoseconds)}",
        f"  Deadline: {_duration_text(q.deadline.nanoseconds)}",
        f"  Liveliness: {q.liveliness.name}",
        f"  Liveliness lease duration: {_duration_text(q.liveliness_lease_duration.nanoseconds)}",
        "",
    ]


def _topic_info(args: argparse.Namespace) -> int:
    with _session() as s:
        s.settle(args.spin_time)
        topic = s.node.resolve_topic_name(args.topic)
        types = dict(s.node.get_topic_names_and_types()).get(topic)
        pubs = [p for p in s.node.get_publishers_info_by_topic(topic)]
        subs = [
            e
            for e in s.node.get_subscriptions_info_by_topic(topic)
            if e.gid not in {x.gid for x in s.node.subscriptions}
        ]
    if types is None:
        return _error(f"unknown topic '{topic}'")
    lines = [f"Type: {'; '.join(types)}", ""]
    lines.append(f"Publisher count: {len(pubs)}")
    lines.append("")
    if args.verbose:
        for info in pubs:
            lines += _endpoint_text(info)
    lines.append(f"Subscription count: {len(subs)}")
    if args.verbose:
        lines.append("")
        for info in subs:
            lines += _endpoint_text(info)
    print("\n".join(lines).rstrip("\n"))
    return 0


# --- echo / hz ------------------------------------------------------------------------------


def _adapted_qos(s: _Session, topic: str, args: argparse.Namespace) -> Any:
    """ros2 topic echo's choice: reliable / transient local only if every publisher offers it."""
    from ros_runtime.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

    pubs = s.node.get_publishers_info_by_topic(topic)
    reliable = all(p.qos_profile.reliability == ReliabilityPolicy.RELIABLE for p in pubs)
    transient = bool(pubs) and all(
        p.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL for p in pubs
    )
    reliability = getattr(args, "qos_reliability", None)
    durability = getattr(args, "qos_durability", None)
    return QoSProfile(
        depth=getattr(args, "qos_depth", 10),
        reliability=(
            ReliabilityPolicy[reliability.upper()]
            if reliability
            else ReliabilityPolicy.RELIABLE
            if reliable
            else ReliabilityPolicy.BEST_EFFORT
        ),
        durability=(
            DurabilityPolicy[durability.upper()]
            if durability
            else DurabilityPolicy.TRANSIENT_LOCAL
            if transient
            else DurabilityPolicy.VOLATILE
        ),
    )


def _wait_for_type(s: _Session, topic: str, timeout: float | None) -> str | None:
    found: list[str] = []

    def known() -> bool:
        types = dict(s.node.get_topic_names_and_types()).get(topic)
        if types and s.node.count_publishers(topic):
            found.append(types[0])
            return True
        return False

    if s.spin_until(known, min(timeout, SPIN_TIME_S) if timeout is not None else SPIN_TIME_S):
        return found[0]
    print(f"WARNING: topic [{topic}] does not appear to be published yet", file=sys.stderr)
    rest = None if timeout is None else max(timeout - SPIN_TIME_S, 0.0)
    if (rest is None or rest > 0) and s.spin_until(known, rest):
        return found[0]
    return None


def _topic_echo(args: argparse.Namespace) -> int:
    import yaml

    from ros_runtime.conversions import message_to_dict
    from ros_runtime.errors import UnknownMessageTypeError
    from ros_runtime.messages import message_class

    deadline = None if args.timeout is None else time.monotonic() + args.timeout
    with _session() as s:
        topic = s.node.resolve_topic_name(args.topic)
        type_name = args.type or _wait_for_type(s, topic, args.timeout)
        if type_name is None:
            return _error(f"no publisher of '{topic}' appeared")
        try:
            cls = message_class(type_name)
        except UnknownMessageTypeError as exc:
            return _error(str(exc))
        if args.type and args.timeout is None:
            s.spin_until(lambda: s.node.count_publishers(topic) > 0, SPIN_TIME_S)
        printed = [0]

        def on_message(msg: Any) -> None:
            data = message_to_dict(msg)
            if args.json:
                text = json.dumps(data, ensure_ascii=False)
            else:
                text = yaml.safe_dump(data, sort_keys=False, allow_unicode=True) + "---"
            print(text, flush=True)
            printed[0] += 1

        s.node.create_subscription(cls, topic, on_message, _adapted_qos(s, topic, args))
        remaining = None if deadline is None else max(deadline - time.monotonic(), 0.0)
        s.spin_until(lambda: args.once and printed[0] > 0, remaining)
        if args.once and not printed[0]:
            return _error(f"no message on '{topic}' within {args.timeout} s")
    return 0


def _rate_text(stamps: list[float]) -> str:
    periods = [b - a for a, b in itertools.pairwise(stamps)]
    mean = sum(periods) / len(periods)
    std = math.sqrt(sum((p - mean) ** 2 for p in periods) / len(periods))
    return (
        f"average rate: {1.0 / mean:.3f}\n"
        f"\tmin: {min(periods):.3f}s max: {max(periods):.3f}s std dev: {std:.5f}s "
        f"window: {len(stamps)}"
    )


def _topic_hz(args: argparse.Namespace) -> int:
    from ros_runtime.messages import message_class

    start = time.monotonic()
    with _session() as s:
        topic = s.node.resolve_topic_name(args.topic)
        type_name = _wait_for_type(s, topic, args.duration)
        if type_name is None:
            return _error(f"no publisher of '{topic}' appeared")
        stamps: list[float] = []

        def on_message(_data: Any) -> None:
            stamps.append(time.monotonic())
            if len(stamps) > args.window:
                del stamps[0]

        s.node.create_subscription(
            message_class(type_name), topic, on_message, _adapted_qos(s, topic, args), raw=True
        )
        next_report = time.monotonic() + 1.0
        while s.ctx.ok():
            if args.duration is not None and time.monotonic() - start >= args.duration:
                break
            s.executor.spin_once(timeout_sec=max(next_report - time.monotonic(), 0.0))
            if time.monotonic() >= next_report:
                next_report += 1.0
                print(_rate_text(stamps) if len(stamps) > 1 else "no new messages", flush=True)
    return 0


# --- pub ------------------------------------------------------------------------------------


def _topic_pub(args: argparse.Namespace) -> int:
    import yaml

    from ros_runtime.conversions import ConversionError, message_from_dict
    from ros_runtime.errors import RosRuntimeError
    from ros_runtime.messages import message_class
    from ros_runtime.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

    times = 1 if args.once else args.times
    if times < 0:
        return _error(f"--times {times}: must be >= 1")
    if not times and args.rate <= 0:
        return _error(f"--rate {args.rate}: must be > 0")
    wait_for = args.wait_matching_subscriptions
    if wait_for is None:
        wait_for = 1 if times else 0
    try:
        cls = message_class(args.type)
        values = yaml.safe_load(args.values) if args.values.strip() else None
        msg = message_from_dict(cls, values)
    except yaml.YAMLError as exc:
        return _error(f"the message is not valid YAML: {exc}")
    except (ConversionError, RosRuntimeError) as exc:
        return _error(str(exc))
    profile = QoSProfile(
        depth=args.qos_depth,
        reliability=ReliabilityPolicy[(args.qos_reliability or "reliable").upper()],
        durability=DurabilityPolicy[(args.qos_durability or "volatile").upper()],
    )
    pkg, _kind, _short = cls.__msgtype__.split("/")
    with _session() as s:
        pub = s.node.create_publisher(cls, args.topic, profile)
        if wait_for:
            print(f"Waiting for at least {wait_for} matching subscription(s)...", flush=True)
            s.spin_until(lambda: pub.get_subscription_count() >= wait_for, None)
            if not s.ctx.ok():
                return 0
        print("publisher: beginning loop", flush=True)
        sent = [0]
        timers: list[Any] = []

        def publish() -> None:
            if times and sent[0] >= times:  # a timer call already queued after the last one
                return
            sent[0] += 1
            print(f"publishing #{sent[0]}: {pkg}.msg.{msg!r}", flush=True)
            pub.publish(msg)
            if times and sent[0] >= times:
                for timer in timers:
                    timer.cancel()

        publish()
        if times != 1:
            timers.append(s.node.create_timer(1.0 / args.rate if args.rate > 0 else 0.0, publish))
            s.spin_until(lambda: bool(times) and sent[0] >= times, None)
        if s.ctx.ok():
            pub.wait_for_all_acked(timeout_sec=2.0)
            s.spin_until(lambda: False, args.keep_alive)
    return 0
