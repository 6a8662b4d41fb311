"""Service and action definitions of ROS 2 Jazzy that the rosbags typestore lacks, as data.

The ``.srv``, ``.action`` and ``.msg`` texts under ``ros_runtime/interfaces/<pkg>/<kind>/`` are
copies of the Jazzy packages' own files (rcl_interfaces 2.0.2: rcl_interfaces,
type_description_interfaces, action_msgs; control_msgs 5.8.0). ``register_interfaces`` adds
the message types they imply to a rosbags typestore, with ROS 2's (rosidl's) names:

- a service ``pkg/srv/Name`` gives ``pkg/srv/Name_Request``, ``pkg/srv/Name_Response`` and the
  service event ``pkg/srv/Name_Event`` (``service_msgs/ServiceEventInfo info``,
  ``Name_Request[<=1] request``, ``Name_Response[<=1] response``);
- an action ``pkg/action/Name`` gives ``Name_Goal``, ``Name_Result``, ``Name_Feedback``, the
  services ``Name_SendGoal`` (request ``unique_identifier_msgs/UUID goal_id``, ``Name_Goal
  goal``; response ``bool accepted``, ``builtin_interfaces/Time stamp``) and ``Name_GetResult``
  (request ``goal_id``; response ``int8 status``, ``Name_Result result``), each with its
  request, response and event, and ``Name_FeedbackMessage`` (``goal_id``, ``feedback``) —
  all under ``pkg/action/``;
- a ``.msg`` file gives ``pkg/msg/Name`` (here control_msgs' tolerances, which
  FollowJointTrajectory references).

``composite_members`` gives the members of a service or action *itself* in rosidl's type
description (``request_message``/``response_message``/``event_message``; ``goal``, ``result``,
``feedback``, ``send_goal_service``, ``get_result_service``, ``feedback_message``), from which
``ros_runtime.type_hash`` computes their RIHS01 hashes.
"""

from __future__ import annotations

import functools
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ros_runtime.errors import InterfaceDefinitionError

INTERFACE_DIR = Path(__file__).resolve().parent / "interfaces"

# rosidl: the line between request and response (and result, feedback of an action).
_SEPARATOR = re.compile(r"^---\s*$", re.MULTILINE)

SERVICE_MEMBERS = ("request_message", "response_message", "event_message")
ACTION_MEMBERS = (
    "goal",
    "result",
    "feedback",
    "send_goal_service",
    "get_result_service",
    "feedback_message",
)


@dataclass(frozen=True)
class ServiceNames:
    """The type names of one service: ``pkg/<kind>/Name`` and its three messages."""

    name: str
    request: str
    response: str
    event: str


@dataclass(frozen=True)
class ActionNames:
    """The type names of one action and of the messages and services rosidl derives from it."""

    name: str
    goal: str
    result: str
    feedback: str
    send_goal: ServiceNames
    get_result: ServiceNames
    feedback_message: str


def _service_names(name: str) -> ServiceNames:
    return ServiceNames(name, f"{name}_Request", f"{name}_Response", f"{name}_Event")


def _action_names(name: str) -> ActionNames:
    return ActionNames(
        name,
        f"{name}_Goal",
        f"{name}_Result",
        f"{name}_Feedback",
        _service_names(f"{name}_SendGoal"),
        _service_names(f"{name}_GetResult"),
        f"{name}_FeedbackMessage",
    )


def _files(kind: str) -> list[Path]:
    return sorted(INTERFACE_DIR.glob(f"*/{kind}/*.{kind}"))


def _type_name(path: Path) -> str:
    return f"{path.parent.parent.name}/{path.parent.name}/{path.stem}"


@functools.cache
def services() -> dict[str, ServiceNames]:
    """Every service of the data files (``pkg/srv/Name``), also the actions' own services."""
    found = {name: _service_names(name) for name in map(_type_name, _files("srv"))}
    for action in actions().values():
        found[action.send_goal.name] = action.send_goal
        found[action.get_result.name] = action.get_result
    return dict(sorted(found.items()))


@functools.cache
def actions() -> dict[str, ActionNames]:
    """Every action of the data files (``pkg/action/Name``)."""
    return {name: _action_names(name) for name in map(_type_name, _files("action"))}


def _sections(path: Path, count: int) -> list[str]:
    text = path.read_text(encoding="utf-8")
    parts = _SEPARATOR.split(text)
    if len(parts) != count:
        msg = f"{path}: {len(parts) - 1} '---' separators, a .{path.suffix[1:]} has {count - 1}"
        raise InterfaceDefinitionError(msg)
    return parts


def _placeholder(type_name: str) -> str:
    """``pkg/Name`` of a derived type, which rosbags' parser turns into ``pkg/msg/Name``."""
    pkg, _kind, name = type_name.split("/")
    return f"{pkg}/{name}"


def _event_text(service: ServiceNames) -> str:
    return (
        "service_msgs/ServiceEventInfo info\n"
        f"{_placeholder(service.request)}[<=1] request\n"
        f"{_placeholder(service.response)}[<=1] response\n"
    )


def message_texts() -> dict[str, str]:
    """``{type name: .msg text}`` of every message type the data files imply, derived ones
    written with ``pkg/Name`` placeholders for the ``pkg/srv/`` and ``pkg/action/`` types."""
    texts: dict[str, str] = {}
    for path in _files("msg"):
        texts[_type_name(path)] = path.read_text(encoding="utf-8")
    for path in _files("srv"):
        service = _service_names(_type_name(path))
        request, response = _sections(path, 2)
        texts[service.request], texts[service.response] = request, response
        texts[service.event] = _event_text(service)
    for path in _files("action"):
        action = _action_names(_type_name(path))
        goal, result, feedback = _sections(path, 3)
        texts[action.goal], texts[action.result], texts[action.feedback] = goal, result, feedback
        send, get = action.send_goal, action.get_result
        texts[send.request] = (
            f"unique_identifier_msgs/UUID goal_id\n{_placeholder(action.goal)} goal\n"
        )
        texts[send.response] = "bool accepted\nbuiltin_interfaces/Time stamp\n"
        texts[send.event] = _event_text(send)
        texts[get.request] = "unique_identifier_msgs/UUID goal_id\n"
        texts[get.response] = f"int8 status\n{_placeholder(action.result)} result\n"
        texts[get.event] = _event_text(get)
        texts[action.feedback_message] = (
            f"unique_identifier_msgs/UUID goal_id\n{_placeholder(action.feedback)} feedback\n"
        )
    return texts


def _renamed(desc: Any, names: dict[str, str]) -> Any:
    """A rosbags field description with the placeholder type names replaced by the real ones."""
    node, arg = desc
    if node.name == "NAME":
        return (node, names.get(arg, arg))
    if node.name in ("ARRAY", "SEQUENCE"):
        inner, length = arg
        return (node, (_renamed(inner, names), length))
    return desc


def interface_fielddefs() -> dict[str, tuple[list[Any], list[Any]]]:
    """rosbags ``fielddefs`` entries (``{name: (constants, fields)}``) of every implied type."""
    from rosbags.typesys import get_types_from_msg

    texts = message_texts()
    real = {f"{pkg}/msg/{name}": full for full in texts for pkg, _k, name in [full.split("/")]}
    defs: dict[str, tuple[list[Any], list[Any]]] = {}
    for full, text in texts.items():
        pkg, _kind, name = full.split("/")
        parsed = get_types_from_msg(text, f"{pkg}/msg/{name}")
        for parsed_name, (consts, fields) in parsed.items():
            fields = [(field, _renamed(desc, real)) for field, desc in fields]
            defs[real.get(parsed_name, parsed_name)] = (list(consts), fields)
    return defs


def register_interfaces(store: Any) -> None:
    """Register every service, action and message type of the data files with ``store``."""
    store.register(interface_fielddefs())


def composite_members(type_name: str) -> tuple[tuple[str, str], ...] | None:
    """``((member, type name), ...)`` of a service or action in its rosidl type description,
    or None when ``type_name`` is neither."""
    service = services().get(type_name)
    if service is not None:
        messages = (service.request, service.response, service.event)
        return tuple(zip(SERVICE_MEMBERS, messages, strict=True))
    action = actions().get(type_name)
    if action is not None:
        parts = (
            action.goal,
            action.result,
            action.feedback,
            action.send_goal.name,
            action.get_result.name,
            action.feedback_message,
        )
        return tuple(zip(ACTION_MEMBERS, parts, strict=True))
    return None
