"""`nutshell goal pose --xyz X Y Z [--rpy R P Y | --quat W X Y Z] [--frame base] [--wait]`.

Publishes one geometry_msgs/PoseStamped on /pose_goal for ik_node, after waiting for a matching
subscriber (like ``ros2 topic pub --once -w 1``). The orientation defaults to the identity
(a default ``Pose``). With ``--wait`` it then follows /ee_pose and exits 0 once the end effector
is within ``--tolerance`` [m] of the goal position (and, when an orientation was given, within
``--angle-tolerance`` [deg] of it), 1 when ``--timeout`` [s] passes first. Exit 1 also when no
subscriber appears within ``--timeout``; 2 on bad arguments.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from typing import Any

BASE_FRAMES = ("", "base", "world")


def register(goal_sub: Any) -> None:
    """Add `pose` to the `goal` group."""
    parser: argparse.ArgumentParser = goal_sub.add_parser(
        "pose", help="publish an end-effector pose goal on /pose_goal (ik_node)"
    )
    parser.add_argument(
        "--xyz", nargs=3, type=float, required=True, metavar=("X", "Y", "Z"), help="[m]"
    )
    orientation = parser.add_mutually_exclusive_group()
    orientation.add_argument(
        "--rpy",
        nargs=3,
        type=float,
        metavar=("R", "P", "Y"),
        help="roll pitch yaw [rad], R = Rz(Y) Ry(P) Rx(R)",
    )
    orientation.add_argument(
        "--quat",
        nargs=4,
        type=float,
        metavar=("W", "X", "Y", "Z"),
        help="unit quaternion (normalised here)",
    )
    parser.add_argument("--frame", default="base", help="header.frame_id (default: base)")
    parser.add_argument("--wait", action="store_true", help="wait until /ee_pose reaches the goal")
    parser.add_argument(
        "--tolerance",
        type=float,
        default=1e-3,
        metavar="M",
        help="position tolerance of --wait [m] (default 0.001)",
    )
    parser.add_argument(
        "--angle-tolerance",
        type=float,
        default=1.0,
        metavar="DEG",
        help="orientation tolerance of --wait [deg] (default 1), when an orientation is given",
    )
    parser.add_argument(
        "--timeout",
        type=float,
        default=30.0,
        metavar="S",
        help="seconds to wait for a subscriber, then (--wait) for the goal (default 30)",
    )
    parser.set_defaults(func=run)


def _fail(message: str, code: int) -> int:
    print(f"nutshell goal pose: error: {message}", file=sys.stderr)
    return code


def goal_quaternion(args: argparse.Namespace) -> list[float] | str:
    """[w, x, y, z] of the goal, or an error message."""
    from robot_model import rotations

    if args.rpy is not None:
        if not all(math.isfinite(v) for v in args.rpy):
            return f"--rpy must be finite, got {args.rpy}"
        R = rotations.rpy_to_matrix(*args.rpy)
        return [float(v) for v in rotations.matrix_to_quaternion(R)]
    if args.quat is not None:
        norm = math.sqrt(sum(v * v for v in args.quat))
        if not math.isfinite(norm) or norm < 1e-9:
            return f"--quat must be a finite, non-zero quaternion, got {args.quat}"
        return [v / norm for v in args.quat]
    return [1.0, 0.0, 0.0, 0.0]


def run(args: argparse.Namespace) -> int:
    """Handler of `nutshell goal pose`."""
    if not all(math.isfinite(v) for v in args.xyz):
        return _fail(f"--xyz must be finite, got {args.xyz}", 2)
    quat = goal_quaternion(args)
    if isinstance(quat, str):
        return _fail(quat, 2)
    for name in ("tolerance", "angle_tolerance", "timeout"):
        value = getattr(args, name)
        if not (math.isfinite(value) and value > 0.0):
            return _fail(f"--{name.replace('_', '-')} must be > 0, got {value}", 2)
    if args.wait and args.frame not in BASE_FRAMES:
        return _fail(
            f"--wait compares with /ee_pose in the base frame; --frame {args.frame!r} "
            f"is not one of {BASE_FRAMES[1:]}",
            2,
        )
    import ros_runtime as rt

    rt.init(args=[])
    try:
        return _publish_and_wait(rt, args, quat)
    finally:
        rt.try_shutdown()


def _angle_deg(R_goal: Any, orientation: Any) -> float:
    """Angle [deg] between the goal rotation and a geometry_msgs/Quaternion."""
    from ik_node.pose_error import rotation_angle
    from robot_model import rotations

    o = orientation
    R = rotations.quaternion_to_matrix([o.w, o.x, o.y, o.z])
    return math.degrees(rotation_angle(R_goal, R))


def _publish_and_wait(rt: Any, args: argparse.Namespace, quat: list[float]) -> int:
    from robot_model import rotations
    from ros_runtime.msg import PoseStamped

    node = rt.Node("nutshell_goal_pose")
    executor = rt.SingleThreadedExecutor()
    executor.add_node(node)
    latest: list[Any] = []
    if args.wait:
        node.create_subscription(PoseStamped, "/ee_pose", latest.append, 10)
    publisher = node.create_publisher(PoseStamped, "/pose_goal", 10)
    deadline = time.monotonic() + args.timeout
    while publisher.get_subscription_count() == 0:
        if time.monotonic() >= deadline:
            return _fail(f"no subscriber on /pose_goal within {args.timeout} s", 1)
        executor.spin_once(timeout_sec=0.05)
    msg = PoseStamped()
    msg.header.frame_id = args.frame
    p = msg.pose.position
    p.x, p.y, p.z = args.xyz
    o = msg.pose.orientation
    o.w, o.x, o.y, o.z = quat
    publisher.publish(msg)
    publisher.wait_for_all_acked(rt.Duration(seconds=2.0))  # both backends take a Duration
    x, y, z = args.xyz
    w, qx, qy, qz = quat
    print(
        f"published /pose_goal xyz=({x:.4f}, {y:.4f}, {z:.4f}) "
        f"quat(w,x,y,z)=({w:.4f}, {qx:.4f}, {qy:.4f}, {qz:.4f}) frame={args.frame}"
    )
    if not args.wait:
        return 0
    check_orientation = args.rpy is not None or args.quat is not None
    R_goal = rotations.quaternion_to_matrix(quat)
    start = time.monotonic()
    deadline = start + args.timeout
    position_error = angle = math.inf
    while time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.05)
        if not latest:
            continue
        ee = latest[-1]
        latest.clear()
        e = ee.pose.position
        position_error = math.dist((e.x, e.y, e.z), (x, y, z))
        angle = _angle_deg(R_goal, ee.pose.orientation) if check_orientation else 0.0
        if position_error <= args.tolerance and angle <= args.angle_tolerance:
            print(
                f"reached: position error {position_error:.3g} m, orientation error "
                f"{angle:.3g} deg after {time.monotonic() - start:.2f} s"
            )
            return 0
    return _fail(
        f"timeout after {args.timeout} s: last /ee_pose position error {position_error:.4g} m, "
        f"orientation error {angle:.4g} deg",
        1,
    )
