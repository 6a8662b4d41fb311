"""Synthetic bags for the tests: payloads from rosbags' serialize_cdr (independent of our codec)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from rosbags.typesys import Stores, get_typestore

from bags.writer import BagWriter

TS: Any = get_typestore(Stores.ROS2_JAZZY)
JOINT_STATE = "sensor_msgs/msg/JointState"
JOINT_TRAJECTORY = "trajectory_msgs/msg/JointTrajectory"
POSE_STAMPED = "geometry_msgs/msg/PoseStamped"
T0_NS = 1_700_000_000_000_000_000

_Time = TS.types["builtin_interfaces/msg/Time"]
_Duration = TS.types["builtin_interfaces/msg/Duration"]
_Header = TS.types["std_msgs/msg/Header"]


def header(stamp_ns: int, frame_id: str = "") -> Any:
    return _Header(stamp=_Time(sec=stamp_ns // 10**9, nanosec=stamp_ns % 10**9), frame_id=frame_id)


def joint_state(
    stamp_ns: int,
    names: Sequence[str],
    position: Sequence[float] | np.ndarray,
    velocity: Sequence[float] | np.ndarray = (),
    effort: Sequence[float] | np.ndarray = (),
    frame_id: str = "",
) -> bytes:
    msg = TS.types[JOINT_STATE](
        header=header(stamp_ns, frame_id),
        name=list(names),
        position=np.asarray(position, dtype=np.float64),
        velocity=np.asarray(velocity, dtype=np.float64),
        effort=np.asarray(effort, dtype=np.float64),
    )
    return bytes(TS.serialize_cdr(msg, JOINT_STATE))


def desired_state(
    stamp_ns: int,
    names: Sequence[str],
    positions: Sequence[float] | np.ndarray,
    velocities: Sequence[float] | np.ndarray = (),
    accelerations: Sequence[float] | np.ndarray = (),
) -> bytes:
    point = TS.types["trajectory_msgs/msg/JointTrajectoryPoint"](
        positions=np.asarray(positions, dtype=np.float64),
        velocities=np.asarray(velocities, dtype=np.float64),
        accelerations=np.asarray(accelerations, dtype=np.float64),
        effort=np.zeros(0),
        time_from_start=_Duration(sec=0, nanosec=0),
    )
    msg = TS.types[JOINT_TRAJECTORY](
        header=header(stamp_ns), joint_names=list(names), points=[point]
    )
    return bytes(TS.serialize_cdr(msg, JOINT_TRAJECTORY))


def pose_stamped(
    stamp_ns: int, position: Sequence[float] | np.ndarray, quat_xyzw: Sequence[float] | np.ndarray
) -> bytes:
    pose = TS.types["geometry_msgs/msg/Pose"](
        position=TS.types["geometry_msgs/msg/Point"](x=position[0], y=position[1], z=position[2]),
        orientation=TS.types["geometry_msgs/msg/Quaternion"](
            x=quat_xyzw[0], y=quat_xyzw[1], z=quat_xyzw[2], w=quat_xyzw[3]
        ),
    )
    msg = TS.types[POSE_STAMPED](header=header(stamp_ns, "world"), pose=pose)
    return bytes(TS.serialize_cdr(msg, POSE_STAMPED))


def string_msg(text: str) -> bytes:
    return bytes(
        TS.serialize_cdr(TS.types["std_msgs/msg/String"](data=text), "std_msgs/msg/String")
    )


def write_joint_state_bag(
    path: Path, n: int, names: Sequence[str] = ("j1", "j2"), **writer_options: object
) -> list[bytes]:
    """A bag with ``n`` JointState messages 10 ms apart; returns the payloads in order."""
    payloads = []
    with BagWriter(path, **writer_options) as w:  # type: ignore[arg-type]
        w.add_topic("/joint_states", JOINT_STATE)
        for i in range(n):
            t = T0_NS + i * 10_000_000
            k = np.arange(len(names))
            data = joint_state(t, names, 0.1 * i + k, 0.01 * k - i, 1.5 * k + i)
            w.write("/joint_states", data, t + 500, t)
            payloads.append(data)
    return payloads


# Texts as rosbag2 0.26 (Jazzy) `ros2 bag record` writes them for a bag "rec" with three
# std_msgs/String messages on /chatter, 1 us apart from T0_NS, laid out by yaml-cpp (checked
# against a bag recorded by ros2 bag record 0.26.5). The rosbag2 record at open (no message
# yet: rosbag2 puts INT64_MAX as the start)...
RECORD_AT_OPEN = """version: 9
storage_identifier: mcap
duration:
  nanoseconds: 0
starting_time:
  nanoseconds_since_epoch: 9223372036854775807
message_count: 0
topics_with_message_count:
  []
compression_format: ""
compression_mode: ""
relative_file_paths:
  - rec_0.mcap
files:
  - path: rec_0.mcap
    starting_time:
      nanoseconds_since_epoch: 9223372036854775807
    duration:
      nanoseconds: 0
    message_count: 0
custom_data: ~
ros_distro: jazzy"""
CHATTER_QOS = """- history: keep_last
  depth: 7
  reliability: best_effort
  durability: volatile
  deadline:
    sec: 9223372036
    nsec: 854775807
  lifespan:
    sec: 9223372036
    nsec: 854775807
  liveliness: automatic
  liveliness_lease_duration:
    sec: 9223372036
    nsec: 854775807
  avoid_ros_namespace_conventions: false"""
STRING_HASH = "RIHS01_df668c740482bbd48fb39d76a70dfd4bd59db1288021743503259e948f6b1a18"  # REP-2016
# ... and at close (the same document metadata.yaml holds under rosbag2_bagfile_information)
RECORD_AT_CLOSE = f"""version: 9
storage_identifier: mcap
duration:
  nanoseconds: 2000
starting_time:
  nanoseconds_since_epoch: {T0_NS}
message_count: 3
topics_with_message_count:
  - topic_metadata:
      name: /chatter
      type: std_msgs/msg/String
      serialization_format: cdr
      offered_qos_profiles:
        - history: keep_last
          depth: 7
          reliability: best_effort
          durability: volatile
          deadline:
            sec: 9223372036
            nsec: 854775807
          lifespan:
            sec: 9223372036
            nsec: 854775807
          liveliness: automatic
          liveliness_lease_duration:
            sec: 9223372036
            nsec: 854775807
          avoid_ros_namespace_conventions: false
      type_description_hash: {STRING_HASH}
    message_count: 3
compression_format: ""
compression_mode: ""
relative_file_paths:
  - rec_0.mcap
files:
  - path: rec_0.mcap
    starting_time:
      nanoseconds_since_epoch: {T0_NS}
    duration:
      nanoseconds: 2000
    message_count: 3
custom_data: ~
ros_distro: jazzy"""
