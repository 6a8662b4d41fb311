"""Exceptions of ros_runtime: one root, one subclass per failure kind."""

from __future__ import annotations


class RosRuntimeError(Exception):
    """Root of every error raised by ros_runtime."""


class DecodeError(RosRuntimeError):
    """A CDR payload does not decode as the expected message type (truncated or malformed)."""


class EncodeError(RosRuntimeError):
    """A message field holds a value that does not fit its ROS type (range, length, kind)."""


class UnknownMessageTypeError(RosRuntimeError):
    """A message type name is not in the ROS 2 Jazzy type store."""


# --- node / DDS layer (ros_runtime.context, node, arguments, names, qos, parameters) ---------


class NotInitializedError(RosRuntimeError):
    """A node or entity was used before ``init()`` or after ``shutdown()``."""


class InvalidNameError(RosRuntimeError, ValueError):
    """A node name, namespace or topic name breaks the ROS 2 naming rules."""


class RosArgumentError(RosRuntimeError, ValueError):
    """A ``--ros-args`` command line or a parameters file cannot be parsed."""


class QoSError(RosRuntimeError, ValueError):
    """A QoS profile holds a value that cannot be mapped to DDS (depth, policy kind)."""


class LoggingError(RosRuntimeError, ValueError):
    """A log filter was given a value it cannot work with (e.g. a negative window)."""


class ParameterError(RosRuntimeError):
    """Root of the parameter errors."""


class ParameterNotDeclaredError(ParameterError, KeyError):
    """A parameter was read or set before it was declared."""


class ParameterAlreadyDeclaredError(ParameterError):
    """A parameter was declared twice on the same node."""


class InvalidParameterTypeError(ParameterError, TypeError):
    """A parameter value does not have the declared type."""


class BackendError(RosRuntimeError):
    """``NUTSHELL_BACKEND`` names an unknown or unavailable backend."""


class TransportError(RosRuntimeError):
    """The DDS layer refused an operation (write, take, entity creation)."""


class UnknownInterfaceTypeError(UnknownMessageTypeError):
    """A service or action type name is not one of ros_runtime's interface definitions."""


class InterfaceDefinitionError(RosRuntimeError):
    """A .srv / .action data file of ros_runtime does not have the sections its kind needs."""
