"""The MCAP ``rosbag2`` metadata record and channel metadata, as rosbag2 0.26 (Jazzy) writes them.

The expected documents below are written by hand from rosbag2's sources (tag 0.26.3, the
Jazzy release ``ros2 bag play`` failed with) and compared with what the ``mcap`` library's own
reader finds in our files:

* rosbag2_storage_mcap/src/mcap_storage.cpp, ``MCAPStorage::update_metadata``: one Metadata
  record named ``rosbag2`` with the single key ``serialized_metadata`` holding
  ``YAML::Dump(YAML::convert<BagMetadata>::encode(metadata))`` (no ``ROS_DISTRO`` key; Humble
  and Iron wrote that instead);
* rosbag2_storage/include/rosbag2_storage/yaml.hpp, ``convert<BagMetadata>::encode`` (key
  order and nesting; ``bag_size`` and a topic's ``id`` are not serialized), and
  rosbag2_storage/src/rosbag2_storage/qos.cpp, ``convert<rclcpp::QoS>::encode`` (version 9:
  enum strings, durations as sec/nsec);
* rosbag2_cpp/src/rosbag2_cpp/writers/sequential_writer.cpp: ``update_metadata`` is called in
  ``open()`` (no topics yet) and in ``close()``, so a finished file has two such records;
* mcap_storage.cpp, ``MCAPStorage::create_topic``: schema named by the type, encoding of the
  message definition (``ros2msg``), channel message encoding ``cdr`` and channel metadata
  ``offered_qos_profiles`` (``serialize_rclcpp_qos_vector``: the YAML list) and
  ``topic_type_hash``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
import yaml
from mcap.reader import make_reader
from rosbags.interfaces import (
    Qos,
    QosDurability,
    QosHistory,
    QosLiveliness,
    QosReliability,
    QosTime,
)
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import Stores, get_typestore

from bags.errors import BagFormatError
from bags.metadata import (
    LATCHED_QOS,
    QosProfile,
    load_serialized_metadata,
    metadata_file_yaml,
    qos_profiles_yaml,
    serialized_metadata,
)
from bags.writer import BagWriter
from tests.bags.synthetic import (
    CHATTER_QOS,
    JOINT_STATE,
    RECORD_AT_CLOSE,
    RECORD_AT_OPEN,
    T0_NS,
    joint_state,
    string_msg,
)

REPO = Path(__file__).resolve().parents[2]
JS_HASH = "RIHS01_a13ee3a330e346c9d87b5aa18d24e11690752bd33a0350f11c5882bc9179260e"
STRING_HASH = "RIHS01_" + "ab" * 32  # given to the writer, so the test does not depend on it
INFINITE = {"sec": 9223372036, "nsec": 854775807}  # RMW_DURATION_INFINITE

# convert<rclcpp::QoS>::encode, version 9, for rclcpp's default profile and a latched one
DEFAULT_PROFILE = {
    "history": "keep_last",
    "depth": 10,
    "reliability": "reliable",
    "durability": "volatile",
    "deadline": INFINITE,
    "lifespan": INFINITE,
    "liveliness": "automatic",
    "liveliness_lease_duration": INFINITE,
    "avoid_ros_namespace_conventions": False,
}
LATCHED_PROFILE = dict(DEFAULT_PROFILE, depth=1, durability="transient_local")

BAG_METADATA_KEYS = [  # convert<BagMetadata>::encode, in its order
    "version",
    "storage_identifier",
    "duration",
    "starting_time",
    "message_count",
    "topics_with_message_count",
    "compression_format",
    "compression_mode",
    "relative_file_paths",
    "files",
    "custom_data",
    "ros_distro",
]
TOPIC_METADATA_KEYS = [  # convert<TopicMetadata>::encode
    "name",
    "type",
    "serialization_format",
    "offered_qos_profiles",
    "type_description_hash",
]

# What SequentialWriter::open() has written right after init_metadata(): no topic, no message.
# (rosbag2 puts INT64_MAX as the start of a bag without messages; we put 0, see bag_metadata.)
EXPECTED_AT_OPEN: dict[str, Any] = {
    "version": 9,
    "storage_identifier": "mcap",
    "duration": {"nanoseconds": 0},
    "starting_time": {"nanoseconds_since_epoch": 0},
    "message_count": 0,
    "topics_with_message_count": [],
    "compression_format": "",
    "compression_mode": "",
    "relative_file_paths": ["shape_0.mcap"],
    "files": [
        {
            "path": "shape_0.mcap",
            "starting_time": {"nanoseconds_since_epoch": 0},
            "duration": {"nanoseconds": 0},
            "message_count": 0,
        }
    ],
    "custom_data": None,
    "ros_distro": "jazzy",
}

# What SequentialWriter::close() has written for the bag of _shape_bag().
EXPECTED_AT_CLOSE: dict[str, Any] = {
    "version": 9,
    "storage_identifier": "mcap",
    "duration": {"nanoseconds": 3_000_000},
    "starting_time": {"nanoseconds_since_epoch": T0_NS},
    "message_count": 4,
    "topics_with_message_count": [
        {
            "topic_metadata": {
                "name": "/joint_states",
                "type": "sensor_msgs/msg/JointState",
                "serialization_format": "cdr",
                "offered_qos_profiles": [DEFAULT_PROFILE],
                "type_description_hash": JS_HASH,
            },
            "message_count": 3,
        },
        {
            "topic_metadata": {
                "name": "/robot_description",
                "type": "std_msgs/msg/String",
                "serialization_format": "cdr",
                "offered_qos_profiles": [LATCHED_PROFILE],
                "type_description_hash": STRING_HASH,
            },
            "message_count": 1,
        },
    ],
    "compression_format": "",
    "compression_mode": "",
    "relative_file_paths": ["shape_0.mcap"],
    "files": [
        {
            "path": "shape_0.mcap",
            "starting_time": {"nanoseconds_since_epoch": T0_NS},
            "duration": {"nanoseconds": 3_000_000},
            "message_count": 4,
        }
    ],
    "custom_data": None,
    "ros_distro": "jazzy",
}


def _shape_bag(path: Path) -> Path:
    with BagWriter(path) as w:
        w.add_topic("/joint_states", JOINT_STATE)
        w.add_topic(
            "/robot_description",
            "std_msgs/msg/String",
            LATCHED_QOS,
            topic_type_hash=STRING_HASH,
        )
        w.write("/robot_description", string_msg("<robot/>"), T0_NS)
        for i in (1, 2, 3):
            w.write("/joint_states", joint_state(i, ["a"], [0.0]), T0_NS + i * 1_000_000)
    return path / f"{path.name}_0.mcap"


def _rosbag2_records(mcap: Path) -> list[Any]:
    with open(mcap, "rb") as f:
        reader = make_reader(f, validate_crcs=True)
        summary = reader.get_summary()
        assert summary is not None
        # rosbag2's read_metadata finds the records through the summary's metadata index
        assert [i.name for i in summary.metadata_indexes] == ["rosbag2", "rosbag2"]
        return list(reader.iter_metadata())


def test_mcap_record_is_the_bare_bag_metadata_rosbag2_writes(tmp_path: Path) -> None:
    records = _rosbag2_records(_shape_bag(tmp_path / "shape"))
    assert [r.name for r in records] == ["rosbag2", "rosbag2"]
    assert [set(r.metadata) for r in records] == [{"serialized_metadata"}] * 2
    at_open, at_close = (yaml.safe_load(r.metadata["serialized_metadata"]) for r in records)
    assert at_open == EXPECTED_AT_OPEN
    assert at_close == EXPECTED_AT_CLOSE
    assert list(at_close) == BAG_METADATA_KEYS
    for topic in at_close["topics_with_message_count"]:
        assert list(topic) == ["topic_metadata", "message_count"]
        assert list(topic["topic_metadata"]) == TOPIC_METADATA_KEYS
        assert list(topic["topic_metadata"]["offered_qos_profiles"][0]) == list(DEFAULT_PROFILE)
    assert list(at_close["files"][0]) == ["path", "starting_time", "duration", "message_count"]


def test_metadata_yaml_wraps_the_same_document(tmp_path: Path) -> None:
    bag = tmp_path / "shape"
    records = _rosbag2_records(_shape_bag(bag))
    on_disk = yaml.safe_load((bag / "metadata.yaml").read_text())
    assert list(on_disk) == ["rosbag2_bagfile_information"]  # MetadataIo::write_metadata
    assert on_disk["rosbag2_bagfile_information"] == EXPECTED_AT_CLOSE
    assert yaml.safe_load(records[-1].metadata["serialized_metadata"]) == EXPECTED_AT_CLOSE


def test_schemas_and_channels_as_create_topic_writes_them(tmp_path: Path) -> None:
    with open(_shape_bag(tmp_path / "shape"), "rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None
    schemas = {s.id: s for s in summary.schemas.values()}
    channels = {c.topic: c for c in summary.channels.values()}
    assert sorted(channels) == ["/joint_states", "/robot_description"]
    expected = {
        "/joint_states": (JOINT_STATE, [DEFAULT_PROFILE], JS_HASH),
        "/robot_description": ("std_msgs/msg/String", [LATCHED_PROFILE], STRING_HASH),
    }
    for topic, (msgtype, profiles, thash) in expected.items():
        ch = channels[topic]
        assert schemas[ch.schema_id].name == msgtype
        assert schemas[ch.schema_id].encoding == "ros2msg"
        assert ch.message_encoding == "cdr"
        assert set(ch.metadata) == {"offered_qos_profiles", "topic_type_hash"}
        assert ch.metadata["topic_type_hash"] == thash
        parsed = yaml.safe_load(ch.metadata["offered_qos_profiles"])
        assert parsed == profiles
        assert list(parsed[0]) == list(DEFAULT_PROFILE)


@pytest.mark.parametrize("text", [RECORD_AT_OPEN, RECORD_AT_CLOSE])
def test_yaml_is_laid_out_byte_for_byte_as_yaml_cpp_emits_it(text: str) -> None:
    """rosbag2's own texts (synthetic.py) come out unchanged: record, metadata.yaml, QoS."""
    document = yaml.safe_load(text)
    assert serialized_metadata(document) == text
    indented = "\n".join(f"  {line}" for line in text.splitlines())
    assert metadata_file_yaml(document) == "rosbag2_bagfile_information:\n" + indented
    assert qos_profiles_yaml([QosProfile(depth=7, reliability="best_effort")]) == CHATTER_QOS
    assert qos_profiles_yaml([]) == "[]"


def test_rosbags_writer_stores_the_same_shape(tmp_path: Path) -> None:
    """A second, independent writer of rosbag2 MCAP files stores the same bare document."""
    ts = get_typestore(Stores.ROS2_JAZZY)
    inf = QosTime(**INFINITE)
    qos = Qos(
        QosHistory.KEEP_LAST,
        10,
        QosReliability.RELIABLE,
        QosDurability.VOLATILE,
        inf,
        inf,
        QosLiveliness.AUTOMATIC,
        inf,
        False,
    )
    theirs_bag = tmp_path / "theirs"
    with Writer(theirs_bag, version=9, storage_plugin=StoragePlugin.MCAP) as w:
        conn = w.add_connection(
            "/joint_states", JOINT_STATE, typestore=ts, offered_qos_profiles=[qos]
        )
        w.write(conn, T0_NS, joint_state(1, ["a"], [0.0]))
    (theirs_file,) = theirs_bag.glob("*.mcap")
    with open(theirs_file, "rb") as f:
        (record,) = [m for m in make_reader(f).iter_metadata() if m.name == "rosbag2"]
    theirs = yaml.safe_load(record.metadata["serialized_metadata"])
    ours = yaml.safe_load(
        _rosbag2_records(_shape_bag(tmp_path / "shape"))[-1].metadata["serialized_metadata"]
    )
    assert set(theirs) == set(ours) == set(BAG_METADATA_KEYS)
    (their_topic,) = theirs["topics_with_message_count"]
    assert set(their_topic["topic_metadata"]) == set(TOPIC_METADATA_KEYS)
    assert their_topic["topic_metadata"]["offered_qos_profiles"] == [DEFAULT_PROFILE]
    assert set(theirs["files"][0]) == set(ours["files"][0])


def test_load_serialized_metadata_takes_bare_and_old_wrapped_documents() -> None:
    bare = yaml.safe_dump(EXPECTED_AT_CLOSE)
    wrapped = yaml.safe_dump({"rosbag2_bagfile_information": EXPECTED_AT_CLOSE})
    assert load_serialized_metadata(bare) == EXPECTED_AT_CLOSE
    assert load_serialized_metadata(wrapped) == EXPECTED_AT_CLOSE
    with pytest.raises(BagFormatError, match="serialized_metadata is not YAML"):
        load_serialized_metadata("version: [9")
    with pytest.raises(BagFormatError, match="not a rosbag2 BagMetadata document"):
        load_serialized_metadata("- 9\n")
    with pytest.raises(BagFormatError, match="not a rosbag2 BagMetadata document"):
        load_serialized_metadata("ROS_DISTRO: humble\n")


def test_only_the_writer_makes_the_rosbag2_record() -> None:
    """Every bag (BagWriter users: recorder, recover, demo, examples) gets the one record."""
    makers = {
        str(p.relative_to(REPO))
        for d in ("bags", "nutshell", "ros_runtime", "examples")
        for p in (REPO / d).rglob("*.py")
        if "metadata_record(" in p.read_text() or 'serialized_metadata"' in p.read_text()
    }
    # mcap_format encodes a Metadata record, metadata makes the rosbag2 one, writer writes it
    assert makers == {"bags/mcap_format.py", "bags/metadata.py", "bags/writer.py"}


def test_version_8_integer_policies_map_to_rmw_names() -> None:
    """Humble/Iron profiles: rmw enum values (rmw/include/rmw/types.h, Jazzy) to their names."""
    v8 = {"history": 2, "depth": 0, "reliability": 4, "durability": 2, "liveliness": 5}
    q = QosProfile.from_dict(v8)
    assert (q.history, q.reliability, q.durability, q.liveliness) == (
        "keep_all",
        "best_available",
        "volatile",
        "best_available",
    )
    assert QosProfile.from_dict({"history": 0, "liveliness": 2}).history == "system_default"
    assert QosProfile.from_dict({"liveliness": 2}).liveliness == "unknown"  # MANUAL_BY_NODE
    assert QosProfile.from_dict({"reliability": 9}).reliability == "unknown"
    with pytest.raises(ValueError, match="QoS history 'True'"):
        QosProfile.from_dict({"history": True})
