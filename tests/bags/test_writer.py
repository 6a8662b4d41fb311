"""The writer's bags read back by rosbags and by the mcap reader, byte for byte."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
import yaml
from mcap.reader import make_reader
from mcap.stream_reader import StreamReader
from rosbags.highlevel import AnyReader
from rosbags.interfaces import ConnectionExtRosbag2
from rosbags.rosbag2 import Reader as Rosbag2Reader

from bags.errors import BagError, BagExistsError
from bags.metadata import parse_qos_profiles
from bags.schema import message_definition
from bags.writer import BagWriter
from tests.bags.synthetic import (
    JOINT_STATE,
    JOINT_TRAJECTORY,
    T0_NS,
    desired_state,
    joint_state,
    string_msg,
    write_joint_state_bag,
)
from tests.bags.test_metadata import BAG_METADATA_KEYS, TOPIC_METADATA_KEYS

# every key rosbag2's yaml.hpp requires in metadata version 9, as test_metadata lists them
REQUIRED_KEYS = set(BAG_METADATA_KEYS)
TOPIC_KEYS = set(TOPIC_METADATA_KEYS)


def _mixed_bag(path: Path, compression: str) -> list[tuple[str, bytes, int, int]]:
    sent = []
    with BagWriter(path, compression=compression, chunk_size=2000) as w:
        w.add_topic("/joint_states", JOINT_STATE)
        w.add_topic("/desired_state", JOINT_TRAJECTORY)
        w.add_topic("/robot_description", "std_msgs/msg/String")
        w.write("/robot_description", string_msg("<robot name='x'/>"), T0_NS, T0_NS - 7)
        sent.append(("/robot_description", string_msg("<robot name='x'/>"), T0_NS, T0_NS - 7))
        for i in range(300):
            t = T0_NS + (i + 1) * 1_000_000
            a = joint_state(t, ["a", "b", "c"], [i, 2 * i, 3.5], [1, 2, 3], [0.5, 0.25, i])
            b = desired_state(t, ["a", "b", "c"], [i + 0.5, 0, 1], [0, 0, 0], [1, 1, 1])
            w.write("/joint_states", a, t + 100, t + 3)
            w.write("/desired_state", b, t + 200, t + 4)
            sent += [("/joint_states", a, t + 100, t + 3), ("/desired_state", b, t + 200, t + 4)]
    return sent


@pytest.mark.parametrize("compression", ["zstd", "lz4", "none"])
def test_rosbags_reads_directory_and_bare_mcap_byte_identical(
    tmp_path: Path, compression: str
) -> None:
    bag = tmp_path / "run"
    sent = _mixed_bag(bag, compression)
    for target in (bag, bag / "run_0.mcap"):
        with AnyReader([target]) as reader:
            got = [(c.topic, bytes(raw), t) for c, t, raw in reader.messages()]
            types = {c.topic: c.msgtype for c in reader.connections}
        assert sorted(got) == sorted((topic, data, log) for topic, data, log, _ in sent)
        assert types["/desired_state"] == JOINT_TRAJECTORY
    with AnyReader([bag]) as reader:  # rosbags decodes with the schema we wrote
        msg: Any = reader.deserialize(next(iter(reader.messages()))[2], "std_msgs/msg/String")
        assert msg.data == "<robot name='x'/>"


def test_rosbag2_reader_of_rosbags_reads_every_message(tmp_path: Path) -> None:
    bag = tmp_path / "run"
    sent = _mixed_bag(bag, "zstd")
    with Rosbag2Reader(bag) as reader:
        got = [(c.topic, bytes(raw), t) for c, t, raw in reader.messages()]
        assert reader.message_count == len(sent)
        assert reader.start_time == T0_NS
        assert reader.duration == 300 * 1_000_000 + 200 + 1  # rosbags: end is exclusive
        conns = {c.topic: c for c in reader.connections}
    assert got == [(topic, data, log) for topic, data, log, _ in sent]
    assert conns["/joint_states"].digest == (
        "RIHS01_a13ee3a330e346c9d87b5aa18d24e11690752bd33a0350f11c5882bc9179260e"
    )
    ext = conns["/joint_states"].ext
    assert isinstance(ext, ConnectionExtRosbag2)
    qos = ext.offered_qos_profiles
    assert [q.depth for q in qos] == [10]
    assert qos[0].reliability.name == "RELIABLE"


@pytest.mark.parametrize("compression", ["zstd", "lz4"])
def test_mcap_reader_with_crc_validation(tmp_path: Path, compression: str) -> None:
    bag = tmp_path / "run"
    sent = _mixed_bag(bag, compression)
    with open(bag / "run_0.mcap", "rb") as f:
        reader = make_reader(f, validate_crcs=True)
        header = reader.get_header()
        summary = reader.get_summary()
        assert summary is not None and summary.statistics is not None
        got = [
            (ch.topic, m.data, m.log_time, m.publish_time) for _, ch, m in reader.iter_messages()
        ]
        metadata = list(reader.iter_metadata())
    assert header.profile == "ros2"
    assert sorted(got) == sorted(sent)  # logTime = receive, publishTime = send
    assert summary.statistics.message_count == len(sent)
    assert summary.statistics.chunk_count > 10  # chunk_size 2000 bytes
    assert {c.compression for c in summary.chunk_indexes} == {compression}
    schemas = {s.name: s for s in summary.schemas.values()}
    assert schemas[JOINT_STATE].encoding == "ros2msg"
    assert schemas[JOINT_STATE].data.decode() == message_definition(JOINT_STATE)
    for ch in summary.channels.values():
        assert ch.message_encoding == "cdr"
        assert ch.metadata["topic_type_hash"].startswith("RIHS01_")
        assert parse_qos_profiles(ch.metadata["offered_qos_profiles"])[0].reliability == "reliable"
    js = next(c for c in summary.channels.values() if c.topic == "/joint_states")
    assert js.metadata["topic_type_hash"] == (
        "RIHS01_a13ee3a330e346c9d87b5aa18d24e11690752bd33a0350f11c5882bc9179260e"
    )
    # the rosbag2 metadata record at open (empty) and at close (complete)
    assert [m.name for m in metadata] == ["rosbag2", "rosbag2"]
    final = yaml.safe_load(metadata[-1].metadata["serialized_metadata"])
    assert final["message_count"] == len(sent)  # the bare BagMetadata (see test_metadata.py)
    with open(bag / "run_0.mcap", "rb") as f:  # every record's CRC, streamed
        assert sum(1 for _ in StreamReader(f, validate_crcs=True).records) > 0


def test_metadata_yaml_has_every_rosbag2_key(tmp_path: Path) -> None:
    bag = tmp_path / "jsbag"
    write_joint_state_bag(bag, 100)
    info = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert set(info) == REQUIRED_KEYS
    assert info["version"] == 9
    assert info["storage_identifier"] == "mcap"
    assert info["message_count"] == 100
    assert info["starting_time"] == {"nanoseconds_since_epoch": T0_NS + 500}
    assert info["duration"] == {"nanoseconds": 990_000_000}
    assert info["relative_file_paths"] == ["jsbag_0.mcap"]
    assert info["files"][0]["path"] == "jsbag_0.mcap"
    assert info["files"][0]["message_count"] == 100
    assert info["ros_distro"] == "jazzy"
    (topic,) = info["topics_with_message_count"]
    assert set(topic["topic_metadata"]) == TOPIC_KEYS
    assert topic["message_count"] == 100
    qos = topic["topic_metadata"]["offered_qos_profiles"][0]
    assert qos["history"] == "keep_last"
    assert qos["deadline"] == {"sec": 9223372036, "nsec": 854775807}


def test_chunks_span_at_most_max_duration(tmp_path: Path) -> None:
    bag = tmp_path / "b"
    write_joint_state_bag(bag, 500, max_chunk_duration=0.25)  # 10 ms apart -> 5 s of data
    with open(bag / "b_0.mcap", "rb") as f:
        summary = make_reader(f, validate_crcs=True).get_summary()
        assert summary is not None
        indexes = list(summary.chunk_indexes)
    assert len(indexes) >= 19
    assert all(c.message_end_time - c.message_start_time <= 250_000_000 for c in indexes)


def test_schema_text_follows_rosbag2_layout() -> None:
    text = message_definition(JOINT_TRAJECTORY)
    sep = "\n" + "=" * 80 + "\n"
    parts = text.split(sep)
    assert parts[0] == (
        "std_msgs/Header header\n"
        "string[] joint_names\n"
        "trajectory_msgs/JointTrajectoryPoint[] points"
    )
    assert [p.split("\n")[0] for p in parts[1:]] == [
        "MSG: std_msgs/Header",
        "MSG: builtin_interfaces/Time",
        "MSG: trajectory_msgs/JointTrajectoryPoint",
        "MSG: builtin_interfaces/Duration",
    ]


def test_never_overwrites(tmp_path: Path) -> None:
    bag = tmp_path / "b"
    write_joint_state_bag(bag, 3)
    before = (bag / "b_0.mcap").read_bytes()
    with pytest.raises(BagExistsError, match="already exists"):
        BagWriter(bag)
    assert (bag / "b_0.mcap").read_bytes() == before


def test_guards(tmp_path: Path) -> None:
    with pytest.raises(BagError, match="compression 'gzip'"):
        BagWriter(tmp_path / "x", compression="gzip")
    with pytest.raises(BagError, match="chunk_size 0"):
        BagWriter(tmp_path / "x", chunk_size=0)
    with pytest.raises(BagError, match="unknown"), BagWriter(tmp_path / "y") as w:
        w.add_topic("/x", "nope_msgs/msg/Nothing")
    with BagWriter(tmp_path / "z") as w:
        w.add_topic("/a", JOINT_STATE)
        with pytest.raises(BagError, match="not declared"):
            w.write("/b", b"\x00\x01\x00\x00", 1)
        with pytest.raises(BagError, match="already recorded as"):
            w.add_topic("/a", JOINT_TRAJECTORY)
    with pytest.raises(BagError, match="closed"):
        w.write("/a", b"\x00\x01\x00\x00", 1)
