"""ROS 2 Jazzy message classes, generated on first use from the rosbags typestore ``ROS2_JAZZY``.

The typestore also holds the messages of the services and actions in
``ros_runtime.interface_defs`` (``rcl_interfaces/srv/GetParameters_Request``,
``control_msgs/action/FollowJointTrajectory_Goal``, ...; DDS names
``pkg::srv::dds_::Name_Request_``).

Every class is a cyclonedds-python ``IdlStruct`` dataclass with the DDS type name
``pkg::msg::dds_::Name_`` (final extensibility, no keys, explicit IDL widths), so it can be used
directly as a DDS topic type, and it behaves like an rclpy message:

- default-constructible with ROS defaults (numbers 0, strings "", nested messages
  default-constructed, sequences empty, fixed arrays filled with zeros / defaults);
- keyword (and positional) arguments, attribute access, ``__msgtype__ = "pkg/msg/Name"``;
- constants of the .msg as class attributes (``Log.INFO == 20``);
- ``==`` compares field by field; list, tuple, ``array.array`` and ``numpy.ndarray`` holding the
  same numbers compare equal.

Value representation (what ``ros_runtime.cdr.decode`` produces and ``encode`` accepts):

- ``bool``, ``int`` (all integer widths, ``byte`` and ``char``), ``float`` (float32/float64),
  ``str`` (string, bounded string);
- numeric sequences decode to ``array.array`` (as in rclpy; ``numpy.asarray`` views it without a
  copy), numeric fixed arrays to ``numpy.ndarray`` (as in rclpy), except 8-bit fixed arrays
  (``uint8``/``byte``/``char``, e.g. ``Gid.data``, ``UUID.uuid``), which are ``bytes``;
- bool sequences / arrays and string sequences / arrays: ``list``; nested: ``list`` of messages;
- when encoding, any of list, tuple, ``array.array``, ``numpy.ndarray`` (and ``bytes`` for 8-bit
  types) is accepted for a numeric sequence or array.

These are also what the binding's own ``IdlStruct.serialize`` accepts (it refuses numpy arrays in
sequences), so a decoded message can be written through either path.

rosbags does not carry the default values written in the .msg files; the only non-zero ones in
the Jazzy interfaces we generate are ``geometry_msgs/Quaternion.w = 1`` (as in rclpy) and
``GetTypeDescription_Request.include_type_sources = true``, applied from ``_MSG_DEFAULTS`` below.
"""

from __future__ import annotations

import array as pyarray
import dataclasses
import functools
import keyword
import threading
import types
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from cyclonedds.idl import IdlStruct
from cyclonedds.idl import types as idl

from ros_runtime.errors import UnknownMessageTypeError
from ros_runtime.interface_defs import register_interfaces

# The binding's generic IDL constructors (typed as plain classes, indexed at run time).
_idl_array: Any = idl.array
_idl_sequence: Any = idl.sequence
_idl_bounded_str: Any = idl.bounded_str

# IDL annotation, Python default and numpy dtype (little endian) of each ROS primitive.
# msg ``char`` is IDL uint8 and msg ``byte`` is IDL octet (rosidl_adapter).
PRIMITIVES: dict[str, tuple[Any, object, str]] = {
    "bool": (bool, False, "?"),
    "byte": (idl.byte, 0, "u1"),
    "char": (idl.uint8, 0, "u1"),
    "int8": (idl.int8, 0, "i1"),
    "uint8": (idl.uint8, 0, "u1"),
    "int16": (idl.int16, 0, "<i2"),
    "uint16": (idl.uint16, 0, "<u2"),
    "int32": (idl.int32, 0, "<i4"),
    "uint32": (idl.uint32, 0, "<u4"),
    "int64": (idl.int64, 0, "<i8"),
    "uint64": (idl.uint64, 0, "<u8"),
    "float32": (idl.float32, 0.0, "<f4"),
    "float64": (idl.float64, 0.0, "<f8"),
}

# 8-bit types whose fixed arrays are ``bytes`` (as the binding's IDL machinery wants them).
BYTE_TYPES = frozenset({"byte", "char", "uint8"})

# Non-zero default values of the .msg files (rosbags drops them).
_MSG_DEFAULTS: dict[tuple[str, str], object] = {
    ("geometry_msgs/msg/Quaternion", "w"): 1.0,
    ("type_description_interfaces/srv/GetTypeDescription_Request", "include_type_sources"): True,
}


@dataclass(frozen=True)
class FieldSpec:
    """One field of a message type, normalised from the rosbags field definition.

    ``base`` is a primitive name (``"float64"``, ``"string"``, ...) or ``""`` for a nested
    message ``nested``; ``container`` is ``""`` (scalar), ``"array"`` (fixed ``length``) or
    ``"sequence"`` (``length`` = upper bound, 0 for unbounded).
    """

    name: str
    ros_name: str
    base: str
    nested: str
    string_bound: int
    container: str
    length: int


@dataclass(frozen=True)
class Constant:
    """A constant of a .msg file: name, primitive type, value."""

    name: str
    base: str
    value: object


_lock = threading.RLock()
_classes: dict[str, type[Any]] = {}


@functools.cache
def typestore() -> Any:
    """The rosbags ROS 2 Jazzy typestore (loaded once, our own instance) with the service and
    action types of ``ros_runtime.interface_defs`` registered."""
    from rosbags.typesys import Stores, get_typestore

    store = get_typestore(Stores.ROS2_JAZZY)  # a new instance on every call
    register_interfaces(store)
    return store


def normalize_type_name(type_name: str) -> str:
    """``pkg/msg/Name`` for ``pkg/msg/Name``, ``pkg/Name`` or ``pkg::msg::dds_::Name_``."""
    name = type_name.strip()
    if "::" in name:
        parts = name.split("::")
        if len(parts) == 4 and parts[2] == "dds_" and parts[3].endswith("_"):
            name = f"{parts[0]}/{parts[1]}/{parts[3][:-1]}"
        else:
            name = "/".join(parts)
    parts = name.split("/")
    if len(parts) == 2:
        name = f"{parts[0]}/msg/{parts[1]}"
    return name


def all_type_names() -> list[str]:
    """Every message type name of the Jazzy typestore, sorted."""
    return sorted(typestore().fielddefs)


def dds_type_name(type_name: str) -> str:
    """DDS type name: ``sensor_msgs/msg/JointState`` -> ``sensor_msgs::msg::dds_::JointState_``."""
    pkg, kind, name = normalize_type_name(type_name).split("/")
    return f"{pkg}::{kind}::dds_::{name}_"


def _fielddef(type_name: str) -> tuple[list[Any], list[Any]]:
    name = normalize_type_name(type_name)
    try:
        consts, fields = typestore().fielddefs[name]
    except KeyError:
        msg = f"message type {type_name!r} is not in the ROS 2 Jazzy typestore"
        raise UnknownMessageTypeError(msg) from None
    return list(consts), list(fields)


def _field_spec(ros_name: str, desc: Any) -> FieldSpec:
    node = desc[0].name
    container, length = "", 0
    if node in ("ARRAY", "SEQUENCE"):
        container = "array" if node == "ARRAY" else "sequence"
        desc, length = desc[1]
        node = desc[0].name
    pyname = f"{ros_name}_" if keyword.iskeyword(ros_name) else ros_name
    if node == "NAME":
        return FieldSpec(pyname, ros_name, "", normalize_type_name(desc[1]), 0, container, length)
    base, bound = desc[1]
    return FieldSpec(pyname, ros_name, base, "", int(bound), container, int(length))


@functools.cache
def message_fields(type_name: str) -> tuple[FieldSpec, ...]:
    """The fields of a Jazzy message type, in wire order (empty messages get the rosidl dummy)."""
    _consts, fields = _fielddef(type_name)
    if not fields:
        dummy = "structure_needs_at_least_one_member"
        return (FieldSpec(dummy, dummy, "uint8", "", 0, "", 0),)
    return tuple(_field_spec(name, desc) for name, desc in fields)


@functools.cache
def message_constants(type_name: str) -> tuple[Constant, ...]:
    """The constants of a Jazzy message type."""
    consts, _fields = _fielddef(type_name)
    return tuple(Constant(name, base, value) for name, base, value in consts)


def _element_annotation(spec: FieldSpec) -> Any:
    if spec.nested:
        return message_class(spec.nested)
    if spec.base == "string":
        return _idl_bounded_str[spec.string_bound] if spec.string_bound else str
    return PRIMITIVES[spec.base][0]


def _annotation(spec: FieldSpec) -> Any:
    element = _element_annotation(spec)
    if spec.container == "array":
        return _idl_array[element, spec.length]
    if spec.container == "sequence":
        return _idl_sequence[element, spec.length] if spec.length else _idl_sequence[element]
    return element


def _default_factory(spec: FieldSpec) -> Callable[[], object] | None:
    """A factory for mutable defaults, or None when a plain immutable default fits."""
    if spec.container == "sequence":
        return list
    if spec.container == "array":
        if spec.nested:
            cls = message_class(spec.nested)
            return lambda: [cls() for _ in range(spec.length)]
        if spec.base == "string":
            return lambda: [""] * spec.length
        if spec.base == "bool":
            return lambda: [False] * spec.length
        if spec.base in BYTE_TYPES:
            return functools.partial(bytes, spec.length)
        return functools.partial(np.zeros, spec.length, dtype=PRIMITIVES[spec.base][2])
    if spec.nested:
        return message_class(spec.nested)
    return None


def _scalar_default(spec: FieldSpec, owner: str) -> object:
    if (owner, spec.ros_name) in _MSG_DEFAULTS:
        return _MSG_DEFAULTS[(owner, spec.ros_name)]
    return "" if spec.base == "string" else PRIMITIVES[spec.base][1]


def _as_comparable(value: object) -> object:
    if isinstance(value, (bytes, bytearray, memoryview)):
        return np.frombuffer(value, dtype=np.uint8)
    if isinstance(value, pyarray.array):
        return np.asarray(value)
    return value


def values_equal(a: object, b: object) -> bool:
    """Field value equality: numbers in list / tuple / array.array / ndarray compare by content."""
    a, b = _as_comparable(a), _as_comparable(b)
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        try:
            return bool(np.array_equal(np.asarray(a), np.asarray(b)))
        except (TypeError, ValueError):
            return False
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return len(a) == len(b) and all(values_equal(x, y) for x, y in zip(a, b, strict=True))
    return bool(a == b)


def _message_eq(self: Any, other: object) -> bool:
    names: tuple[str, ...] = self.__ros_fields__
    if type(other) is not type(self):
        return NotImplemented  # type: ignore[no-any-return]
    return all(values_equal(getattr(self, name), getattr(other, name)) for name in names)


def _rebuild(type_name: str, state: dict[str, Any]) -> Any:
    """Unpickle a message: the class is found by its ROS type name, not its module path."""
    obj = object.__new__(message_class(type_name))
    obj.__dict__.update(state)
    return obj


def _message_reduce(self: Any) -> tuple[Any, ...]:
    return (_rebuild, (self.__msgtype__, dict(self.__dict__)))


def _build_class(type_name: str) -> type[Any]:
    specs = message_fields(type_name)
    annotations = {spec.name: _annotation(spec) for spec in specs}
    defaults: dict[str, object] = {}
    for spec in specs:
        factory = _default_factory(spec)
        if factory is None:
            defaults[spec.name] = _scalar_default(spec, type_name)
        else:
            defaults[spec.name] = dataclasses.field(default_factory=factory)
    short_name = type_name.rsplit("/", 1)[1]

    def body(namespace: dict[str, Any]) -> None:
        namespace["__annotations__"].update(annotations)
        namespace.update(defaults)
        for const in message_constants(type_name):
            namespace[const.name] = const.value
        namespace["__msgtype__"] = type_name
        namespace["__ros_fields__"] = tuple(spec.name for spec in specs)
        namespace["__eq__"] = _message_eq
        namespace["__reduce__"] = _message_reduce
        namespace["__module__"] = "ros_runtime.msg"
        namespace["__qualname__"] = short_name
        namespace["__doc__"] = f"ROS 2 Jazzy message {type_name} (generated from rosbags)."

    cls = types.new_class(short_name, (IdlStruct,), {"typename": dds_type_name(type_name)}, body)
    return dataclass(eq=False)(cls)


def message_class(type_name: str) -> type[Any]:
    """The generated class of a Jazzy message type (``"sensor_msgs/msg/JointState"``), cached.

    The type and its dependencies are generated on first use. Raises
    UnknownMessageTypeError for a name not in the typestore.
    """
    name = normalize_type_name(type_name)
    cls = _classes.get(name)
    if cls is not None:
        return cls
    with _lock:
        cls = _classes.get(name)
        if cls is None:
            _fielddef(name)  # raises for unknown names before anything is built
            cls = _build_class(name)
            _classes[name] = cls
        return cls


def message_type_name(msg_or_cls: object) -> str:
    """``pkg/msg/Name`` of a message instance or class (its ``__msgtype__``)."""
    name = getattr(msg_or_cls, "__msgtype__", None)
    if not isinstance(name, str):
        msg = f"{msg_or_cls!r} is not a ROS message (no __msgtype__)"
        raise UnknownMessageTypeError(msg)
    return name
