"""rosbag2 metadata (version 9): the BagMetadata document, QoS profile strings, their YAML.

One document, two places, as rosbag2 0.26 (Jazzy) writes them:

* ``metadata.yaml`` holds it under the key ``rosbag2_bagfile_information``
  (``MetadataIo::write_metadata`` in rosbag2_storage/src/rosbag2_storage/metadata_io.cpp);
* the MCAP file holds it *bare* in a Metadata record named ``rosbag2`` with the single key
  ``serialized_metadata`` (``MCAPStorage::update_metadata`` in
  rosbag2_storage_mcap/src/mcap_storage.cpp). The reader side there (``read_metadata``) decodes
  the text directly as a BagMetadata, so a wrapped document fails with
  ``invalid node; first invalid key: "version"``.

The document's keys, their order and nesting are those of ``YAML::convert<BagMetadata>::encode``
(rosbag2_storage/include/rosbag2_storage/yaml.hpp); the text is laid out in yaml-cpp's block
style (sequences indented under their key, ``~`` for null, ``""`` for quoted strings, no final
newline): for the documents we write, the same bytes as rosbag2's own files.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Any

import yaml

from bags.errors import BagFormatError

METADATA_VERSION = 9
STORAGE_IDENTIFIER = "mcap"
ROS_DISTRO = "jazzy"
METADATA_FILE_KEY = "rosbag2_bagfile_information"  # the one key of metadata.yaml
MCAP_RECORD_NAME = "rosbag2"  # name of the MCAP Metadata record
SERIALIZED_METADATA_KEY = "serialized_metadata"  # its key holding the bare document (Jazzy)
ROS_DISTRO_KEY = "ROS_DISTRO"  # its only key in bags from Humble and Iron
INFINITE_SEC = 9223372036
INFINITE_NSEC = 854775807

_HISTORY = ("keep_last", "keep_all", "system_default", "unknown")
_RELIABILITY = ("reliable", "best_effort", "system_default", "best_available", "unknown")
_DURABILITY = ("volatile", "transient_local", "system_default", "best_available", "unknown")
_LIVELINESS = ("automatic", "manual_by_topic", "system_default", "best_available", "unknown")

# Metadata versions <= 8 (Humble, Iron) store the policies as the rmw enum values
# (rmw/include/rmw/types.h); liveliness 2 is the deprecated MANUAL_BY_NODE, which has no name.
_V8_POLICIES: dict[str, tuple[str, ...]] = {
    "history": ("system_default", "keep_last", "keep_all", "unknown"),
    "reliability": ("system_default", "reliable", "best_effort", "unknown", "best_available"),
    "durability": ("system_default", "transient_local", "volatile", "unknown", "best_available"),
    "liveliness": (
        "system_default",
        "automatic",
        "unknown",
        "manual_by_topic",
        "unknown",
        "best_available",
    ),
}


def _policy(data: dict[str, Any], name: str, default: str) -> str:
    """A policy as its version-9 name; an integer (version <= 8) is mapped to its name."""
    value = data.get(name, default)
    if isinstance(value, int) and not isinstance(value, bool):
        names = _V8_POLICIES[name]
        return names[value] if 0 <= value < len(names) else "unknown"
    return str(value)


@dataclass(frozen=True)
class QosProfile:
    """An offered QoS profile as rosbag2 stores it (enum strings of metadata version 9).

    Durations are ``(sec, nsec)``; the default ``(9223372036, 854775807)`` means infinite.
    """

    history: str = "keep_last"
    depth: int = 10
    reliability: str = "reliable"
    durability: str = "volatile"
    deadline: tuple[int, int] = (INFINITE_SEC, INFINITE_NSEC)
    lifespan: tuple[int, int] = (INFINITE_SEC, INFINITE_NSEC)
    liveliness: str = "automatic"
    liveliness_lease_duration: tuple[int, int] = (INFINITE_SEC, INFINITE_NSEC)
    avoid_ros_namespace_conventions: bool = False

    def __post_init__(self) -> None:
        for name, value, allowed in (
            ("history", self.history, _HISTORY),
            ("reliability", self.reliability, _RELIABILITY),
            ("durability", self.durability, _DURABILITY),
            ("liveliness", self.liveliness, _LIVELINESS),
        ):
            if value not in allowed:
                raise ValueError(f"QoS {name} {value!r} is not one of {allowed}")
        if self.depth < 0:
            raise ValueError(f"QoS depth {self.depth} is negative")

    def to_dict(self) -> dict[str, Any]:
        """The profile as the mapping rosbag2 writes (key order as rosbag2)."""

        def dur(d: tuple[int, int]) -> dict[str, int]:
            return {"sec": int(d[0]), "nsec": int(d[1])}

        return {
            "history": self.history,
            "depth": int(self.depth),
            "reliability": self.reliability,
            "durability": self.durability,
            "deadline": dur(self.deadline),
            "lifespan": dur(self.lifespan),
            "liveliness": self.liveliness,
            "liveliness_lease_duration": dur(self.liveliness_lease_duration),
            "avoid_ros_namespace_conventions": bool(self.avoid_ros_namespace_conventions),
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> QosProfile:
        """Inverse of ``to_dict`` (missing keys take the defaults).

        Also reads the integer policies of metadata version 8 and older, as rosbag2's
        ``convert<rclcpp::QoS>::decode`` does.
        """

        def dur(value: Any) -> tuple[int, int]:
            if value is None:
                return (INFINITE_SEC, INFINITE_NSEC)
            return (int(value.get("sec", 0)), int(value.get("nsec", 0)))

        return cls(
            history=_policy(data, "history", "keep_last"),
            depth=int(data.get("depth", 10)),
            reliability=_policy(data, "reliability", "reliable"),
            durability=_policy(data, "durability", "volatile"),
            deadline=dur(data.get("deadline")),
            lifespan=dur(data.get("lifespan")),
            liveliness=_policy(data, "liveliness", "automatic"),
            liveliness_lease_duration=dur(data.get("liveliness_lease_duration")),
            avoid_ros_namespace_conventions=bool(data.get("avoid_ros_namespace_conventions")),
        )


DEFAULT_QOS = QosProfile()
SENSOR_DATA_QOS = QosProfile(depth=5, reliability="best_effort")
LATCHED_QOS = QosProfile(depth=1, durability="transient_local")


def qos_profiles_yaml(profiles: list[QosProfile]) -> str:
    """The ``offered_qos_profiles`` channel-metadata string: a YAML list of profiles.

    What ``serialize_rclcpp_qos_vector`` (rosbag2_storage/src/rosbag2_storage/qos.cpp)
    stores: ``YAML::Dump`` of the list of version-9 profile mappings.
    """
    return _dump([p.to_dict() for p in profiles])


def parse_qos_profiles(text: str) -> list[QosProfile]:
    """Parse an ``offered_qos_profiles`` string (as written by rosbag2 or by us)."""
    if not text.strip():
        return []
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise BagFormatError(f"offered_qos_profiles is not YAML: {exc}") from exc
    if not isinstance(data, list) or not all(isinstance(item, dict) for item in data):
        raise BagFormatError(f"offered_qos_profiles is not a list of profiles: {text[:80]!r}")
    try:
        return [QosProfile.from_dict(item) for item in data]
    except (ValueError, TypeError, AttributeError) as exc:
        raise BagFormatError(f"offered_qos_profiles: {exc}") from exc


@dataclass
class TopicInfo:
    """One topic of a bag with its message count."""

    name: str
    type: str
    type_hash: str = ""
    qos: list[QosProfile] = field(default_factory=lambda: [DEFAULT_QOS])
    message_count: int = 0


@dataclass
class FileInfo:
    """One storage file of a bag (relative path) with its time range [ns] and count."""

    path: str
    starting_time_ns: int = 0
    duration_ns: int = 0
    message_count: int = 0


def bag_metadata(
    topics: list[TopicInfo], files: list[FileInfo], compression: str = ""
) -> dict[str, Any]:
    """The BagMetadata document (version 9) of a bag, bare (without the metadata.yaml key).

    Keys in the order of ``YAML::convert<BagMetadata>::encode`` (rosbag2_storage yaml.hpp);
    ``bag_size`` and a topic's ``id`` are never serialized there, so they are not here.

    ``compression`` is the MCAP chunk compression; metadata ``compression_format`` stays
    empty because chunk compression is internal to the MCAP storage (rosbag2 writes its own
    ``compression_format`` only for file/message compression, which readers must undo).
    A bag without messages has start 0 and duration 0 (rosbag2 itself would write the
    largest int64 as the start of an empty bag).
    """
    del compression  # chunk compression is inside the MCAP file, not a rosbag2 compression mode
    start = min((f.starting_time_ns for f in files if f.message_count), default=0)
    end = max((f.starting_time_ns + f.duration_ns for f in files if f.message_count), default=0)
    return {
        "version": METADATA_VERSION,
        "storage_identifier": STORAGE_IDENTIFIER,
        "duration": {"nanoseconds": int(end - start)},
        "starting_time": {"nanoseconds_since_epoch": int(start)},
        "message_count": int(sum(f.message_count for f in files)),
        "topics_with_message_count": [
            {
                "topic_metadata": {
                    "name": t.name,
                    "type": t.type,
                    "serialization_format": "cdr",
                    "offered_qos_profiles": [q.to_dict() for q in t.qos],
                    "type_description_hash": t.type_hash,
                },
                "message_count": int(t.message_count),
            }
            for t in topics
        ],
        "compression_format": "",
        "compression_mode": "",
        "relative_file_paths": [f.path for f in files],
        "files": [
            {
                "path": f.path,
                "starting_time": {"nanoseconds_since_epoch": int(f.starting_time_ns)},
                "duration": {"nanoseconds": int(f.duration_ns)},
                "message_count": int(f.message_count),
            }
            for f in files
        ],
        "custom_data": None,  # rosbag2 encodes an empty custom_data map as null
        "ros_distro": ROS_DISTRO,
    }


class _Rosbag2Dumper(yaml.SafeDumper):  # type: ignore[misc]  # yaml has no stubs here
    """PyYAML laid out like yaml-cpp's emitter: indented block sequences, ``~``, ``""``."""

    def increase_indent(self, flow: bool = False, indentless: bool = False) -> None:
        super().increase_indent(flow, False)

    def choose_scalar_style(self) -> str:
        style = str(super().choose_scalar_style())
        return '"' if style == "'" else style


def _represent_none(dumper: yaml.SafeDumper, _value: None) -> yaml.ScalarNode:
    return dumper.represent_scalar("tag:yaml.org,2002:null", "~")


_Rosbag2Dumper.add_representer(type(None), _represent_none)


# PyYAML writes an empty sequence as "key: []", yaml-cpp as "key:" and "[]" indented below it
_EMPTY_SEQUENCE_VALUE = re.compile(r"^((?: |- )*)([^ \n][^\n]*): \[\]$", re.MULTILINE)


def _empty_sequence_below(match: re.Match[str]) -> str:
    prefix, key = match.group(1), match.group(2)
    return f"{prefix}{key}:\n{' ' * (len(prefix) + 2)}[]"


def _dump(data: Any) -> str:
    text = yaml.dump(data, Dumper=_Rosbag2Dumper, sort_keys=False, default_flow_style=False)
    return _EMPTY_SEQUENCE_VALUE.sub(_empty_sequence_below, str(text)).rstrip("\n")


def metadata_file_yaml(document: dict[str, Any]) -> str:
    """The text of ``metadata.yaml``: the document under ``rosbag2_bagfile_information``."""
    return _dump({METADATA_FILE_KEY: document})


def serialized_metadata(document: dict[str, Any]) -> str:
    """The ``serialized_metadata`` text of the MCAP ``rosbag2`` record: the bare document."""
    return _dump(document)


def mcap_metadata_record(document: dict[str, Any]) -> tuple[str, dict[str, str]]:
    """Name and key/value map of the MCAP Metadata record rosbag2_storage_mcap writes.

    ``MCAPStorage::update_metadata`` (Jazzy): name ``rosbag2``, the one key
    ``serialized_metadata``; no ``ROS_DISTRO`` key (the distro is inside the document).
    """
    return MCAP_RECORD_NAME, {SERIALIZED_METADATA_KEY: serialized_metadata(document)}


def load_metadata(text: str) -> dict[str, Any]:
    """Parse ``metadata.yaml`` text; returns the ``rosbag2_bagfile_information`` mapping."""
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise BagFormatError(f"metadata.yaml is not YAML: {exc}") from exc
    if not isinstance(data, dict) or "rosbag2_bagfile_information" not in data:
        raise BagFormatError("metadata.yaml has no 'rosbag2_bagfile_information' key")
    info = data["rosbag2_bagfile_information"]
    if not isinstance(info, dict):
        raise BagFormatError("metadata.yaml: 'rosbag2_bagfile_information' is not a mapping")
    return info


def load_serialized_metadata(text: str) -> dict[str, Any]:
    """Parse the ``serialized_metadata`` text of an MCAP ``rosbag2`` record.

    Returns the BagMetadata mapping. Accepts the bare document rosbag2 (Jazzy) and we write,
    and the form our writer used before, wrapped in ``rosbag2_bagfile_information``.
    """
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise BagFormatError(f"serialized_metadata is not YAML: {exc}") from exc
    if isinstance(data, dict) and set(data) == {METADATA_FILE_KEY}:
        data = data[METADATA_FILE_KEY]
    if not isinstance(data, dict) or "version" not in data:
        raise BagFormatError(
            f"serialized_metadata is not a rosbag2 BagMetadata document: {text[:80]!r}"
        )
    return data
