"""Service and action types: the generated message classes of each, with their type hashes.

``service_type("rcl_interfaces/srv/GetParameters")`` gives the request, response and event
classes (``message_class("rcl_interfaces/srv/GetParameters_Request")`` ...), the DDS type names
rmw_cyclonedds uses for the request and reply topics (``rcl_interfaces::srv::dds_::
GetParameters_Request_`` / ``_Response_``) and the RIHS01 hashes of the service and of its
messages; ``action_type("control_msgs/action/FollowJointTrajectory")`` the same for an action
(goal, result, feedback, the send_goal and get_result services, the feedback message). The
types are those of ``ros_runtime.interface_defs``.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Any

from ros_runtime.errors import UnknownInterfaceTypeError
from ros_runtime.interface_defs import ServiceNames, actions, services
from ros_runtime.messages import dds_type_name, message_class
from ros_runtime.type_hash import type_hash


@dataclass(frozen=True)
class ServiceType:
    """A service type: ``name`` (``pkg/srv/Name``), its message classes and hashes."""

    name: str
    request: type[Any]
    response: type[Any]
    event: type[Any]
    type_hash: str

    @property
    def request_dds_type(self) -> str:
        """DDS type name of the request topic (``pkg::srv::dds_::Name_Request_``)."""
        return dds_type_name(self.request.__msgtype__)

    @property
    def response_dds_type(self) -> str:
        """DDS type name of the reply topic (``pkg::srv::dds_::Name_Response_``)."""
        return dds_type_name(self.response.__msgtype__)


@dataclass(frozen=True)
class ActionType:
    """An action type: ``name`` (``pkg/action/Name``), its messages, services and hash."""

    name: str
    goal: type[Any]
    result: type[Any]
    feedback: type[Any]
    send_goal: ServiceType
    get_result: ServiceType
    feedback_message: type[Any]
    type_hash: str


def _service(names: ServiceNames) -> ServiceType:
    return ServiceType(
        names.name,
        message_class(names.request),
        message_class(names.response),
        message_class(names.event),
        type_hash(names.name),
    )


def _normalize(type_name: str, kind: str) -> str:
    parts = type_name.strip().split("/")
    if len(parts) == 2:
        parts.insert(1, kind)
    return "/".join(parts)


def service_type(type_name: str) -> ServiceType:
    """The service ``pkg/srv/Name`` (or ``pkg/Name``; an action's ``pkg/action/Name_SendGoal``
    and ``_GetResult`` too), built once. Raises UnknownInterfaceTypeError for any other name."""
    return _service_type(_normalize(type_name, "srv"))


@functools.cache
def _service_type(name: str) -> ServiceType:
    names = services().get(name)
    if names is None:
        known = ", ".join(services())
        msg = f"service type {name!r} is not defined in ros_runtime (known: {known})"
        raise UnknownInterfaceTypeError(msg)
    return _service(names)


def action_type(type_name: str) -> ActionType:
    """The action ``pkg/action/Name`` (or ``pkg/Name``), built once. Raises
    UnknownInterfaceTypeError for any other name."""
    return _action_type(_normalize(type_name, "action"))


@functools.cache
def _action_type(name: str) -> ActionType:
    names = actions().get(name)
    if names is None:
        known = ", ".join(actions())
        msg = f"action type {name!r} is not defined in ros_runtime (known: {known})"
        raise UnknownInterfaceTypeError(msg)
    return ActionType(
        names.name,
        message_class(names.goal),
        message_class(names.result),
        message_class(names.feedback),
        _service(names.send_goal),
        _service(names.get_result),
        message_class(names.feedback_message),
        type_hash(names.name),
    )
