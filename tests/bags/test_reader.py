"""BagReader: our bags and rosbags' bags, topic filters, and clear errors on broken files."""

from __future__ import annotations

import shutil
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from mcap.reader import make_reader
from rosbags.highlevel import AnyReader
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import Stores, get_typestore

from bags.errors import (
    BagCorruptError,
    BagError,
    BagFormatError,
    BagIncompleteError,
    BagTopicError,
)
from bags.reader import BagReader
from tests.bags.synthetic import (
    CHATTER_QOS,
    JOINT_STATE,
    RECORD_AT_CLOSE,
    RECORD_AT_OPEN,
    STRING_HASH,
    T0_NS,
    joint_state,
    string_msg,
    write_joint_state_bag,
)


def test_reads_back_every_message_with_both_times(tmp_path: Path) -> None:
    bag = tmp_path / "b"
    sent = write_joint_state_bag(bag, 250, chunk_size=3000)
    with BagReader(bag) as r:
        assert r.message_count == 250
        assert r.topic("/joint_states").type == JOINT_STATE
        assert r.topic("/joint_states").message_count == 250
        assert r.files[0].chunk_count > 5
        msgs = list(r.messages())
        assert [m.data for m in msgs] == sent
        assert [m.log_time_ns for m in msgs] == [T0_NS + i * 10_000_000 + 500 for i in range(250)]
        assert [m.publish_time_ns for m in msgs] == [T0_NS + i * 10_000_000 for i in range(250)]
        msg = r.deserialize(msgs[3])
        assert list(msg.name) == ["j1", "j2"]
        np.testing.assert_array_equal(msg.position, 0.1 * 3 + np.arange(2))
        assert r.start_ns == T0_NS + 500
        with pytest.raises(BagTopicError, match="no topic '/nope'"):
            list(r.messages(["/nope"]))


def test_reads_a_bag_written_by_rosbags(tmp_path: Path) -> None:
    ts = get_typestore(Stores.ROS2_JAZZY)
    bag = tmp_path / "rb"
    sent = []
    with Writer(bag, version=9, storage_plugin=StoragePlugin.MCAP) as w:
        conn = w.add_connection("/joint_states", JOINT_STATE, typestore=ts)
        other = w.add_connection("/other", JOINT_STATE, typestore=ts)
        for i in range(40):
            data = joint_state(T0_NS + i, ["a"], [float(i)])
            w.write(conn if i % 2 else other, T0_NS + i, data)
            sent.append(("/joint_states" if i % 2 else "/other", data))
    with BagReader(bag) as r:
        assert sorted(r.topics) == ["/joint_states", "/other"]
        assert [(m.topic, m.data) for m in r.messages()] == sent
        assert [m.data for m in r.messages(["/other"])] == [d for t, d in sent if t == "/other"]


def _chunk_offsets(mcap: Path) -> list[tuple[int, int]]:
    with open(mcap, "rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None
    return [(c.chunk_start_offset, c.chunk_length) for c in summary.chunk_indexes]


def test_truncated_file_gives_a_clear_error(tmp_path: Path) -> None:
    bag = tmp_path / "b"
    write_joint_state_bag(bag, 100, chunk_size=2000)
    mcap = bag / "b_0.mcap"
    data = mcap.read_bytes()
    mcap.write_bytes(data[: len(data) // 2])
    with pytest.raises(BagIncompleteError, match=r"incomplete .*nutshell bag recover"):
        BagReader(bag)
    (bag / "metadata.yaml").unlink()
    with pytest.raises(BagIncompleteError, match=r"no metadata.yaml .*nutshell bag recover"):
        BagReader(bag)
    mcap.write_bytes(data[:5])
    with pytest.raises(BagFormatError, match="not an MCAP file"):
        BagReader(mcap)


@pytest.mark.parametrize("compression", ["none", "zstd"])
def test_crc_corrupted_chunk_gives_a_clear_error(tmp_path: Path, compression: str) -> None:
    bag = tmp_path / "b"
    write_joint_state_bag(bag, 100, chunk_size=2000, compression=compression)
    mcap = bag / "b_0.mcap"
    data = bytearray(mcap.read_bytes())
    start, length = _chunk_offsets(mcap)[2]
    data[start + length - 20] ^= 0xFF  # a byte near the end of chunk 2's records
    mcap.write_bytes(bytes(data))
    with BagReader(bag) as r, pytest.raises(BagCorruptError, match=r"chunk at byte \d+: .*"):
        list(r.messages())
    with BagReader(bag) as r, pytest.raises(BagCorruptError, match=r"CRC mismatch|decompress"):
        list(r.messages())


def test_corrupted_summary_gives_a_clear_error(tmp_path: Path) -> None:
    bag = tmp_path / "b"
    write_joint_state_bag(bag, 10)
    mcap = bag / "b_0.mcap"
    data = bytearray(mcap.read_bytes())
    data[-60] ^= 0x01  # inside the summary section
    mcap.write_bytes(bytes(data))
    with pytest.raises(BagCorruptError, match="summary CRC mismatch"):
        BagReader(bag)


def test_missing_file_and_not_a_bag(tmp_path: Path) -> None:
    with pytest.raises(BagError, match="does not exist"):
        BagReader(tmp_path / "nothing")
    bag = tmp_path / "b"
    write_joint_state_bag(bag, 3)
    shutil.copy(bag / "b_0.mcap", tmp_path / "copy.mcap")
    with BagReader(tmp_path / "copy.mcap") as r:  # a bare .mcap opens too
        assert r.message_count == 3
    (bag / "b_0.mcap").unlink()
    with pytest.raises(BagError, match="missing"):
        BagReader(bag)


FIXTURES = Path(__file__).resolve().parent / "data"


def test_reads_a_bag_from_before_the_metadata_record_fix(tmp_path: Path) -> None:
    """Our bags whose rosbag2 record still wraps the document in rosbag2_bagfile_information."""
    bag = tmp_path / "pre_fix_bag"
    shutil.copytree(FIXTURES / "pre_fix_bag", bag)
    with open(bag / "pre_fix_bag_0.mcap", "rb") as f:  # it really has the old wrapped form
        old = [m for m in make_reader(f).iter_metadata() if m.name == "rosbag2"][-1]
    assert old.metadata["serialized_metadata"].startswith("rosbag2_bagfile_information:")
    expected = write_joint_state_bag(tmp_path / "same", 5)  # what made the fixture
    for target in (bag, bag / "pre_fix_bag_0.mcap"):
        with BagReader(target) as r:
            assert [m.data for m in r.messages()] == expected
            assert r.topic("/joint_states").qos[0].depth == 10
            meta = r.storage_metadata
            assert meta is not None and meta["message_count"] == 5
            assert r.ros_distro == "jazzy"
    with AnyReader([bag]) as reader:
        assert [bytes(raw) for _, _, raw in reader.messages()] == expected


def _ros2_style_bag(
    bag: Path, records: list[dict[str, str]], qos_text: str, metadata_yaml: str | None
) -> list[bytes]:
    from mcap.writer import CompressionType
    from mcap.writer import Writer as McapWriter

    bag.mkdir()
    sent = [string_msg(f"hi {i}") for i in range(3)]
    with open(bag / f"{bag.name}_0.mcap", "wb") as f:
        w: Any = McapWriter(f, compression=CompressionType.NONE)
        w.start(profile="ros2", library="libmcap 1.4.0")
        w.add_metadata("rosbag2", records[0])
        sid = w.register_schema("std_msgs/msg/String", "ros2msg", b"string data")
        cid = w.register_channel(
            "/chatter",
            "cdr",
            sid,
            {"offered_qos_profiles": qos_text, "topic_type_hash": STRING_HASH},
        )
        for i, data in enumerate(sent):
            w.add_message(cid, T0_NS + i * 1000, data, T0_NS + i * 1000 - 5)
        for record in records[1:]:
            w.add_metadata("rosbag2", record)
        w.finish()
    if metadata_yaml is not None:
        (bag / "metadata.yaml").write_text(metadata_yaml)
    return sent


def test_reads_a_bag_laid_out_like_jazzy_ros2_bag_record(tmp_path: Path) -> None:
    """Made with the mcap library's writer as rosbag2_storage_mcap lays a file out (no chunk
    compression by default, the rosbag2 record at open and at close)."""
    bag = tmp_path / "rec"
    wrapped = "rosbag2_bagfile_information:\n" + "\n".join(
        f"  {line}" for line in RECORD_AT_CLOSE.splitlines()
    )
    records = [{"serialized_metadata": RECORD_AT_OPEN}, {"serialized_metadata": RECORD_AT_CLOSE}]
    sent = _ros2_style_bag(bag, records, CHATTER_QOS, wrapped)
    for target in (bag, bag / "rec_0.mcap"):
        with BagReader(target) as r:
            assert [(m.topic, m.data, m.log_time_ns) for m in r.messages()] == [
                ("/chatter", d, T0_NS + i * 1000) for i, d in enumerate(sent)
            ]
            chatter = r.topic("/chatter")
            assert (chatter.message_count, chatter.schema_encoding) == (3, "ros2msg")
            assert chatter.type_hash == STRING_HASH
            assert [(q.depth, q.reliability) for q in chatter.qos] == [(7, "best_effort")]
            meta = r.storage_metadata
            assert meta is not None
            assert meta["message_count"] == 3  # the record written at close wins
            assert meta["topics_with_message_count"][0]["topic_metadata"]["name"] == "/chatter"
            assert r.ros_distro == "jazzy"
            assert r.deserialize(next(r.messages())).data == "hi 0"


def test_reads_humble_and_iron_bags(tmp_path: Path) -> None:
    """Before Jazzy the record held only ROS_DISTRO and the QoS policies were integers."""
    v8_qos = (
        "- history: 1\n  depth: 7\n  reliability: 2\n  durability: 1\n"
        "  deadline:\n    sec: 9223372036\n    nsec: 854775807\n"
        "  lifespan:\n    sec: 9223372036\n    nsec: 854775807\n  liveliness: 3\n"
        "  liveliness_lease_duration:\n    sec: 9223372036\n    nsec: 854775807\n"
        "  avoid_ros_namespace_conventions: false"
    )
    bag = tmp_path / "humble"
    sent = _ros2_style_bag(bag, [{"ROS_DISTRO": "humble"}], v8_qos, None)
    with BagReader(bag / "humble_0.mcap") as r:
        assert [m.data for m in r.messages()] == sent
        assert r.storage_metadata is None
        assert r.ros_distro == "humble"
        (qos,) = r.topic("/chatter").qos
        assert (qos.history, qos.reliability, qos.durability, qos.liveliness) == (
            "keep_last",
            "best_effort",
            "transient_local",
            "manual_by_topic",
        )


def test_unreadable_qos_and_metadata_records_give_clear_errors(tmp_path: Path) -> None:
    bad = tmp_path / "badqos"
    _ros2_style_bag(bad, [{"ROS_DISTRO": "iron"}], "- history: sometimes\n", None)
    with pytest.raises(BagFormatError, match="offered_qos_profiles: QoS history 'sometimes'"):
        BagReader(bad / "badqos_0.mcap")
    scalar = tmp_path / "scalarqos"
    _ros2_style_bag(scalar, [{"ROS_DISTRO": "iron"}], "keep_last", None)
    with pytest.raises(BagFormatError, match="not a list of profiles"):
        BagReader(scalar / "scalarqos_0.mcap")
    broken = tmp_path / "brokenmeta"
    _ros2_style_bag(broken, [{"serialized_metadata": "- just a list"}], CHATTER_QOS, None)
    with BagReader(broken / "brokenmeta_0.mcap") as r:
        with pytest.raises(BagFormatError, match="not a rosbag2 BagMetadata document"):
            r.storage_metadata  # noqa: B018
        assert r.ros_distro == ""  # unknown, but the bag still reads
        assert len(list(r.messages())) == 3
