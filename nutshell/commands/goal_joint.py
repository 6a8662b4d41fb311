"""`nutshell goal joint --positions Q.. [--time T] [--via "Q.." --times T..] [--wait]`.

Publishes one trajectory_msgs/JointTrajectory on /joint_goal for trajectory_node, after
waiting for a matching subscription (like ``ros2 topic pub --once -w 1``):

- ``--positions``: the goal [rad] or [m], one value per joint, in the order of
  ``--names``; without ``--names`` in the order of ``--robot``'s joints, and without
  either in the order the first /joint_states message lists them (the simulator's
  model order; the printed line shows which joint got which value);
- ``--via "Q.."`` (repeatable): via points before the goal, same order (spaces or
  commas; ``--via="-0.1 .."`` when the first value is negative, argparse's rule);
- ``--time T``: time_from_start of the goal [s]; ``--times``: one per point (vias and
  goal), or one per via together with ``--time``. No times at all = every
  time_from_start 0 = "as fast as the limits allow" (trajectory_node's convention);
- ``--profile NAME``: this goal's profile, sent as ``header.frame_id = "profile=NAME"``
  (trajectory_msgs has no profile field; trajectory_node reads this form, any other
  frame_id leaves its ``profile`` parameter in charge). Without it the node's parameter
  decides.

The goal starts on receipt (header.stamp 0). With ``--wait`` it then follows
/joint_states and exits 0 once every goal joint is within ``--tolerance`` of its goal
position, 1 when ``--timeout`` [s] passes first. A goal the node rejects is only seen
as that timeout (the rejection is in the node's log). Exit 1 also when no subscriber
(or, for the names, no /joint_states) appears within ``--timeout``; 2 on bad arguments.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

GOAL_TOPIC = "/joint_goal"
STATE_TOPIC = "/joint_states"


def register(goal_sub: Any) -> None:
    """Add `joint` to the `goal` group."""
    parser: argparse.ArgumentParser = goal_sub.add_parser(
        "joint", help="publish a joint-space goal on /joint_goal (trajectory_node)"
    )
    parser.add_argument(
        "--positions", nargs="+", type=float, required=True, metavar="Q", help="goal [rad]/[m]"
    )
    parser.add_argument(
        "--time", type=float, metavar="T", help="time_from_start of the goal [s] (default: fastest)"
    )
    parser.add_argument(
        "--via",
        action="append",
        default=[],
        metavar='"Q .."',
        help='a via point before the goal, quoted (repeatable, in order); write --via="-0.1 .."'
        " when the first value is negative",
    )
    parser.add_argument(
        "--times", nargs="+", type=float, metavar="T", help="time_from_start of every point [s]"
    )
    parser.add_argument("--names", nargs="+", metavar="JOINT", help="joint names of the values")
    parser.add_argument("--robot", help="take the joint names from this robot (name or URDF)")
    parser.add_argument(
        "--profile", help="profile for this goal (header.frame_id 'profile=NAME'), e.g. quintic"
    )
    parser.add_argument(
        "--wait", action="store_true", help="wait until /joint_states reaches the goal"
    )
    parser.add_argument(
        "--tolerance",
        type=float,
        default=1e-3,
        metavar="TOL",
        help="position tolerance of --wait per joint [rad]/[m] (default 0.001)",
    )
    parser.add_argument(
        "--timeout",
        type=float,
        default=10.0,
        metavar="S",
        help="seconds to wait for a subscriber, then (--wait) for the goal (default 10)",
    )
    parser.set_defaults(func=run)


@dataclass(frozen=True)
class JointGoalRequest:
    """What the arguments ask for: points (via points, then the goal) and their times."""

    points: list[list[float]]
    times: list[float] | None  # [s] per point, None = every time_from_start 0 (fastest)
    profile: str | None

    @property
    def goal(self) -> list[float]:
        return self.points[-1]


def _numbers(text: str, what: str) -> list[float]:
    try:
        values = [float(v) for v in text.replace(",", " ").split()]
    except ValueError:
        raise ValueError(f"{what}: {text!r} is not a list of numbers") from None
    return values


def request_from_args(args: argparse.Namespace) -> JointGoalRequest:
    """The goal of the arguments, or ValueError with the message for the user."""
    goal = list(args.positions)
    n = len(goal)
    points = []
    for k, text in enumerate(args.via):
        via = _numbers(text, f"--via {k}")
        if len(via) != n:
            raise ValueError(f"--via {k}: {len(via)} values, --positions has {n}")
        points.append(via)
    points.append(goal)
    for k, point in enumerate(points):
        if not all(math.isfinite(v) for v in point):
            what = "--positions" if k == len(points) - 1 else f"--via {k}"
            raise ValueError(f"{what}: values must be finite, got {point}")
    m = len(points)
    times: list[float] | None
    if args.times is not None:
        given = list(args.times)
        if args.time is not None:
            given.append(args.time)
        if len(given) != m:
            raise ValueError(
                f"--times: {len(given)} time(s) for {m} point(s) "
                "(one per via point and the goal, or one per via point with --time)"
            )
        times = given
    elif args.time is not None:
        if m > 1:
            raise ValueError("--time with --via: give --times for the via points too")
        times = [args.time]
    else:
        times = None
    if times is not None:
        previous = 0.0
        for k, t in enumerate(times):
            if not (math.isfinite(t) and t > previous):
                raise ValueError(
                    f"times: {t} s for point {k} must be finite and after "
                    f"{'the start' if k == 0 else f'{previous} s'} (strictly increasing)"
                )
            previous = t
    profile = args.profile
    if profile is not None:
        from trajectory_node.planning import PROFILES

        if profile not in PROFILES:
            raise ValueError(f"--profile {profile!r}: expected one of {', '.join(PROFILES)}")
    for name in ("tolerance", "timeout"):
        value = getattr(args, name)
        if not (math.isfinite(value) and value > 0.0):
            raise ValueError(f"--{name} must be > 0, got {value}")
    if args.names is not None:
        if len(args.names) != n:
            raise ValueError(f"--names: {len(args.names)} names for {n} positions")
        if len(set(args.names)) != n:
            raise ValueError(f"--names: repeated joint name in {args.names}")
    return JointGoalRequest(points, times, profile)


def goal_message(request: JointGoalRequest, names: Sequence[str]) -> Any:
    """The trajectory_msgs/JointTrajectory for ``request`` (header.stamp 0: start now)."""
    from ros_runtime.msg import Duration, JointTrajectory, JointTrajectoryPoint

    msg = JointTrajectory()
    msg.header.frame_id = "" if request.profile is None else f"profile={request.profile}"
    msg.joint_names = list(names)
    times = request.times if request.times is not None else [0.0] * len(request.points)
    points = []
    for q, t in zip(request.points, times, strict=True):
        sec, nanosec = divmod(round(t * 1e9), 1_000_000_000)
        points.append(
            JointTrajectoryPoint(
                positions=[float(v) for v in q], time_from_start=Duration(sec=sec, nanosec=nanosec)
            )
        )
    msg.points = points
    return msg


def position_error(goal: dict[str, float], names: Sequence[str], positions: Any) -> float:
    """max over the goal joints of |q - q_goal| in one /joint_states (inf if one is missing)."""
    measured = dict(zip((str(n) for n in names), positions, strict=False))
    worst = 0.0
    for name, target in goal.items():
        value = measured.get(name)
        if value is None or not math.isfinite(float(value)):
            return math.inf
        worst = max(worst, abs(float(value) - target))
    return worst


def _fail(message: str, code: int) -> int:
    print(f"nutshell goal joint: error: {message}", file=sys.stderr)
    return code


def run(args: argparse.Namespace) -> int:
    """Handler of `nutshell goal joint`."""
    try:
        request = request_from_args(args)
    except ValueError as exc:
        return _fail(str(exc), 2)
    names: list[str] | None = list(args.names) if args.names is not None else None
    if names is None and args.robot is not None:
        import robot_model

        try:
            robot = robot_model.load(args.robot)
        except (robot_model.RobotModelError, OSError, ValueError) as exc:
            return _fail(f"--robot {args.robot!r}: {exc}", 2)
        names = list(robot.joint_names)
        if len(names) != len(request.goal):
            return _fail(
                f"--positions: {len(request.goal)} values, robot {robot.name!r} has "
                f"{len(names)} joints",
                2,
            )
    import ros_runtime as rt

    rt.init(args=[])
    try:
        return _publish_and_wait(rt, args, request, names)
    finally:
        rt.try_shutdown()


def _publish_and_wait(
    rt: Any, args: argparse.Namespace, request: JointGoalRequest, names: list[str] | None
) -> int:
    from ros_runtime.msg import JointState, JointTrajectory

    node = rt.Node("nutshell_goal_joint")
    executor = rt.SingleThreadedExecutor()
    executor.add_node(node)
    states: list[Any] = []
    if args.wait or names is None:
        node.create_subscription(JointState, STATE_TOPIC, states.append, 10)
    publisher = node.create_publisher(JointTrajectory, GOAL_TOPIC, 10)
    deadline = time.monotonic() + args.timeout
    while publisher.get_subscription_count() == 0 or (names is None and not states):
        if time.monotonic() >= deadline:
            if publisher.get_subscription_count() == 0:
                return _fail(f"no subscriber on {GOAL_TOPIC} within {args.timeout} s", 1)
            return _fail(
                f"no {STATE_TOPIC} within {args.timeout} s to take the joint names from "
                "(give --names or --robot)",
                1,
            )
        executor.spin_once(timeout_sec=0.05)
    if names is None:
        names = [str(n) for n in states[0].name]
        if len(names) != len(request.goal):
            return _fail(
                f"--positions: {len(request.goal)} values, {STATE_TOPIC} has {len(names)} "
                f"joints {names} (give --names)",
                2,
            )
    publisher.publish(goal_message(request, names))
    publisher.wait_for_all_acked(rt.Duration(seconds=2.0))  # both backends take a Duration
    times = "fastest" if request.times is None else f"times {request.times} s"
    profile = request.profile or "the node's profile"
    print(
        f"published {GOAL_TOPIC}: {len(request.points)} point(s), goal "
        f"{dict(zip(names, request.goal, strict=True))}, {times}, {profile}"
    )
    if not args.wait:
        return 0
    goal = dict(zip(names, request.goal, strict=True))
    states.clear()
    start = time.monotonic()
    deadline = start + args.timeout
    error = math.inf
    while time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.05)
        if not states:
            continue
        latest = states[-1]
        states.clear()
        error = position_error(goal, latest.name, latest.position)
        if error <= args.tolerance:
            print(f"reached: max joint error {error:.3g} after {time.monotonic() - start:.2f} s")
            return 0
    return _fail(
        f"timeout after {args.timeout} s: last {STATE_TOPIC} max joint error {error:.4g} "
        f"(tolerance {args.tolerance:g})",
        1,
    )
