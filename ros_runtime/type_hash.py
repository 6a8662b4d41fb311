"""REP-2016 type hashes (``RIHS01_<sha256 hex>``) of ROS 2 Jazzy message types.

Follows rosidl_generator_type_description: the hashed JSON is
``{"type_description": T, "referenced_type_descriptions": [every nested type, recursively,
sorted by type_name]}`` where each type is ``{"type_name", "fields": [{"name", "type":
{"type_id", "capacity", "string_capacity", "nested_type_name"}}]}`` (no default values),
serialised by ``json.dumps`` with separators ``(", ", ": ")`` and key order as written.

A service or action is described the same way, as a type whose fields are its messages and
services (rosidl_generator_type_description): a service ``pkg/srv/Name`` has ``request_message``,
``response_message``, ``event_message`` (``Name_Request``, ``Name_Response``, ``Name_Event``), an
action ``goal``, ``result``, ``feedback``, ``send_goal_service``, ``get_result_service``,
``feedback_message``; its referenced types are every type reachable from them, services
included, sorted by name (``ros_runtime.interface_defs.composite_members``).

The hash is computed from the IDL that rosidl_adapter makes from the .msg file, in which msg
``char`` is ``uint8`` (type id 3). rosbags 0.11.9 ``hash_rihs01`` uses the id of IDL ``char``
(13) instead, so for the Jazzy types containing ``char`` (``rmw_dds_common/msg/Gid`` and its
users, ``std_msgs/msg/Char``, ``service_msgs/msg/ServiceEventInfo``) rosbags' hash differs
from what ROS 2 advertises; ours matches ROS (``ParticipantEntitiesInfo`` ->
``RIHS01_91a0593bacdcc50ea9bdcf849a938b128412cc1ea821245c663bcd26f83c295e``, as rmw publishes).
"""

from __future__ import annotations

import functools
import hashlib
import json
from typing import Any

from ros_runtime.interface_defs import composite_members
from ros_runtime.messages import FieldSpec, message_fields, normalize_type_name

# type_description_interfaces/msg/FieldType ids of the primitives (msg char is IDL uint8).
TYPE_IDS: dict[str, int] = {
    "int8": 2,
    "uint8": 3,
    "int16": 4,
    "uint16": 5,
    "int32": 6,
    "uint32": 7,
    "int64": 8,
    "uint64": 9,
    "float32": 10,
    "float64": 11,
    "char": 3,
    "bool": 15,
    "byte": 16,
    "string": 17,
}
NESTED_TYPE_ID = 1
BOUNDED_STRING_TYPE_ID = 21
ARRAY_OFFSET = 48
BOUNDED_SEQUENCE_OFFSET = 96
UNBOUNDED_SEQUENCE_OFFSET = 144


def _field_type(spec: FieldSpec) -> dict[str, Any]:
    if spec.container == "array":
        offset, capacity = ARRAY_OFFSET, spec.length
    elif spec.container == "sequence" and spec.length:
        offset, capacity = BOUNDED_SEQUENCE_OFFSET, spec.length
    elif spec.container == "sequence":
        offset, capacity = UNBOUNDED_SEQUENCE_OFFSET, 0
    else:
        offset, capacity = 0, 0
    if spec.nested:
        base_id = NESTED_TYPE_ID
    elif spec.base == "string" and spec.string_bound:
        base_id = BOUNDED_STRING_TYPE_ID
    else:
        base_id = TYPE_IDS[spec.base]
    return {
        "type_id": offset + base_id,
        "capacity": capacity,
        "string_capacity": spec.string_bound,
        "nested_type_name": spec.nested,
    }


def _fields(type_name: str) -> tuple[FieldSpec, ...]:
    """The fields of a message, or the members of a service or action (nested, no container)."""
    members = composite_members(type_name)
    if members is None:
        return message_fields(type_name)
    return tuple(FieldSpec(name, name, "", nested, 0, "", 0) for name, nested in members)


def individual_type_description(type_name: str) -> dict[str, Any]:
    """The ``IndividualTypeDescription`` of one type (as a JSON-ready dict)."""
    name = normalize_type_name(type_name)
    return {
        "type_name": name,
        "fields": [
            {"name": spec.ros_name, "type": _field_type(spec)} for spec in _fields(name)
        ],
    }


def referenced_types(type_name: str) -> list[str]:
    """Every type nested in ``type_name``, recursively, sorted by name (itself excluded)."""
    seen: set[str] = set()
    stack = [normalize_type_name(type_name)]
    while stack:
        for spec in _fields(stack.pop()):
            if spec.nested and spec.nested not in seen:
                seen.add(spec.nested)
                stack.append(spec.nested)
    seen.discard(normalize_type_name(type_name))
    return sorted(seen)


def type_description(type_name: str) -> dict[str, Any]:
    """The ``TypeDescription`` that REP-2016 hashes."""
    return {
        "type_description": individual_type_description(type_name),
        "referenced_type_descriptions": [
            individual_type_description(name) for name in referenced_types(type_name)
        ],
    }


@functools.cache
def type_hash(type_name: str) -> str:
    """``RIHS01_<64 lowercase hex>`` of a Jazzy message, service or action type
    (``sensor_msgs/msg/JointState``, ``rcl_interfaces/srv/GetParameters``)."""
    text = json.dumps(type_description(type_name), separators=(", ", ": "), sort_keys=False)
    return "RIHS01_" + hashlib.sha256(text.encode("utf-8")).hexdigest()
