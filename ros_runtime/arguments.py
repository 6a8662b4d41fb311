"""The ROS 2 command line: ``--ros-args ... [--]`` sections and parameters files (as rcl parses).

Inside a ``--ros-args`` section (several sections may appear, each ends at ``--`` or the end):

- ``-p`` / ``--param [node:]name:=value``: the value is YAML (``1`` int, ``1.0`` double,
  ``true`` bool, ``[1, 2]`` array, anything else a string);
- ``--params-file FILE``: a ROS 2 parameters file (below);
- ``-r`` / ``--remap [node:]from:=to``: topic remaps, ``__ns:=/ns``, ``__node:=name``;
- ``--log-level [name:=]LEVEL``, ``-e`` / ``--enclave E`` and the ``--(enable|disable)-*-logs``
  flags are accepted.

Anything else inside a section raises RosArgumentError; arguments outside the sections are the
program's own (``remove_ros_args``).

Parameters file (rcl_yaml_param_parser): top-level keys are node names, possibly with
namespace (``/ns/node``), nested (``ns: {node: ...}``) or with wildcards (``/**`` every node,
``*`` one name token, ``**`` any number of tokens); under each, ``ros__parameters`` holds the
values, nested mappings giving dotted names (``a: {b: 1}`` is ``a.b``).
Later sources override earlier ones, in the order they appear on the command line.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from ros_runtime.errors import RosArgumentError
from ros_runtime.names import RemapRule
from ros_runtime.parameters import ParameterType

ROS_ARGS_FLAG = "--ros-args"
ROS_ARGS_END = "--"
_LOG_LEVELS = ("DEBUG", "INFO", "WARN", "ERROR", "FATAL")
_FLAGS_WITHOUT_VALUE = {
    "--enable-rosout-logs",
    "--disable-rosout-logs",
    "--enable-stdout-logs",
    "--disable-stdout-logs",
    "--enable-external-lib-logs",
    "--disable-external-lib-logs",
}


@dataclass(frozen=True)
class ParameterOverride:
    """One parameter value for the nodes matching ``node_pattern`` (``/**`` for all)."""

    node_pattern: str
    name: str
    value: Any
    source: str


@dataclass
class RosArguments:
    """Everything a ``--ros-args`` command line says, in order."""

    parameters: list[ParameterOverride] = field(default_factory=list)
    remaps: list[RemapRule] = field(default_factory=list)
    log_levels: dict[str, str] = field(default_factory=dict)
    enclave: str | None = None
    unparsed: list[str] = field(default_factory=list)
    flags: dict[str, bool] = field(default_factory=dict)  # "rosout", "stdout", "external_lib"

    def enabled(self, flag: str, default: bool = True) -> bool:
        """Whether ``--enable-<flag>-logs`` / ``--disable-<flag>-logs`` leaves it on."""
        return self.flags.get(flag, default)

    def parameters_for(self, node_fqn: str) -> dict[str, Any]:
        """The parameter overrides that apply to the node ``/ns/name`` (later ones win)."""
        values: dict[str, Any] = {}
        for override in self.parameters:
            if node_name_matches(override.node_pattern, node_fqn):
                values[override.name] = override.value
        return values

    def extend(self, other: RosArguments) -> RosArguments:
        """A new RosArguments: ``self`` followed by ``other`` (``other`` wins on conflicts)."""
        return RosArguments(
            parameters=[*self.parameters, *other.parameters],
            remaps=[*other.remaps, *self.remaps],
            log_levels={**self.log_levels, **other.log_levels},
            enclave=other.enclave or self.enclave,
            unparsed=[*self.unparsed, *other.unparsed],
            flags={**self.flags, **other.flags},
        )


def _split_assignment(text: str, flag: str) -> tuple[str | None, str, str]:
    """``[node:]key:=value`` -> (node, key, value)."""
    if ":=" not in text:
        raise RosArgumentError(f"{flag} {text!r}: expected 'name:=value'")
    left, value = text.split(":=", 1)
    node: str | None = None
    if ":" in left:
        node, left = left.split(":", 1)
        if not node:
            raise RosArgumentError(f"{flag} {text!r}: empty node name before ':'")
    if not left:
        raise RosArgumentError(f"{flag} {text!r}: empty name before ':='")
    return node, left, value


class ParamsFileLoader(yaml.SafeLoader):  # type: ignore[misc]
    """YAML as rcl_yaml_param_parser reads it: tags are ignored, each node is built by its kind.

    rcl parses the libyaml event stream and never looks at application tags, so a file that
    ``yaml.dump`` wrote (launch_ros writes lists of a parameters dict as
    ``!!python/tuple [...]``) loads in rclpy. Here an unknown tag on a sequence gives a list, on
    a mapping a dict, on a scalar the value the untagged scalar would have; nothing is executed.
    """

    def construct_undefined(self, node: yaml.Node) -> Any:
        if isinstance(node, yaml.SequenceNode):
            return self.construct_sequence(node, deep=True)
        if isinstance(node, yaml.MappingNode):
            return self.construct_mapping(node, deep=True)
        assert isinstance(node, yaml.ScalarNode)
        value = self.construct_scalar(node)
        if node.style in ("'", '"'):
            return value
        tag = self.resolve(yaml.ScalarNode, value, (True, False))
        return self.yaml_constructors[tag](self, yaml.ScalarNode(tag, value))


ParamsFileLoader.add_constructor(None, ParamsFileLoader.construct_undefined)


def parse_parameter_value(text: str, where: str) -> Any:
    """A ``-p`` value: YAML scalar or flow sequence, checked to be a ROS parameter type."""
    try:
        value = yaml.load(text, Loader=ParamsFileLoader) if text.strip() else text
    except yaml.YAMLError as exc:
        raise RosArgumentError(f"{where}: value {text!r} is not valid YAML: {exc}") from None
    return _checked_value(value, where)


def _checked_value(value: Any, where: str) -> Any:
    if value is None:
        raise RosArgumentError(f"{where}: a parameter needs a value (got an empty YAML value)")
    if isinstance(value, dict):
        raise RosArgumentError(f"{where}: a mapping is not a parameter value")
    if not isinstance(value, (bool, int, float, str, list)):
        value = str(value)  # dates and the like stay text, as in rcl
    if isinstance(value, list):
        if not value:
            raise RosArgumentError(f"{where}: an empty list has no parameter type")
        try:
            kind = ParameterType.from_parameter_value(value)
        except Exception as exc:
            raise RosArgumentError(f"{where}: {exc}") from None
        if kind == ParameterType.BYTE_ARRAY:
            raise RosArgumentError(f"{where}: byte arrays cannot be given as YAML")
    return value


def parse_ros_args(args: Sequence[str]) -> RosArguments:
    """Parse a full argv (program name included or not) into a RosArguments."""
    result = RosArguments()
    i, n = 0, len(args)
    in_section = False
    while i < n:
        arg = args[i]
        if arg == ROS_ARGS_FLAG:
            in_section = True
            i += 1
            continue
        if not in_section:
            result.unparsed.append(arg)
            i += 1
            continue
        if arg == ROS_ARGS_END:
            in_section = False
            i += 1
            continue
        if arg in _FLAGS_WITHOUT_VALUE:
            state, _, rest = arg[2:].partition("-")
            result.flags[rest.removesuffix("-logs").replace("-", "_")] = state == "enable"
            i += 1
            continue
        if i + 1 >= n or args[i + 1] in (ROS_ARGS_FLAG, ROS_ARGS_END):
            raise RosArgumentError(f"ROS argument {arg!r} needs a value")
        value = args[i + 1]
        if arg in ("-p", "--param"):
            node, name, text = _split_assignment(value, arg)
            pattern = "/**" if node is None else _node_key(node)
            where = f"{arg} {value}"
            result.parameters.append(
                ParameterOverride(pattern, name, parse_parameter_value(text, where), where)
            )
        elif arg in ("-r", "--remap"):
            node, match, replacement = _split_assignment(value, arg)
            result.remaps.append(RemapRule(match, replacement, node))
        elif arg == "--params-file":
            result.parameters.extend(load_params_file(value))
        elif arg == "--log-level":
            if ":=" in value:
                logger, level = value.split(":=", 1)
            else:
                logger, level = "", value
            if level.upper() not in _LOG_LEVELS:
                msg = f"--log-level {value!r}: level must be one of {', '.join(_LOG_LEVELS)}"
                raise RosArgumentError(msg)
            result.log_levels[logger] = level.upper()
        elif arg in ("-e", "--enclave"):
            result.enclave = value
        else:
            raise RosArgumentError(f"unknown ROS argument {arg!r} after --ros-args")
        i += 2
    return result


def remove_ros_args(args: Sequence[str]) -> list[str]:
    """``args`` without the ``--ros-args`` sections (rclpy.utilities.remove_ros_args)."""
    out: list[str] = []
    in_section = False
    for arg in args:
        if arg == ROS_ARGS_FLAG:
            in_section = True
        elif in_section and arg == ROS_ARGS_END:
            in_section = False
        elif not in_section:
            out.append(arg)
    return out


# --- parameters files -------------------------------------------------------------------------


def _node_key(key: str) -> str:
    key = key.strip()
    return key if key.startswith("/") else "/" + key


def load_params_file(path: str | Path) -> list[ParameterOverride]:
    """The overrides of a ROS 2 parameters file, in file order."""
    file = Path(path)
    try:
        text = file.read_text(encoding="utf-8")
    except OSError as exc:
        raise RosArgumentError(f"--params-file {file}: cannot read: {exc.strerror}") from None
    try:
        doc = yaml.load(text, Loader=ParamsFileLoader)  # builds plain data only
    except yaml.YAMLError as exc:
        raise RosArgumentError(f"--params-file {file}: not valid YAML: {exc}") from None
    if doc is None:
        return []
    if not isinstance(doc, dict):
        raise RosArgumentError(f"--params-file {file}: top level must map node names")
    overrides: list[ParameterOverride] = []
    _walk_nodes(doc, "", file, overrides)
    return overrides


def _walk_nodes(
    tree: dict[Any, Any], prefix: str, file: Path, out: list[ParameterOverride]
) -> None:
    for key, sub in tree.items():
        name = f"{prefix}/{str(key).strip('/')}" if prefix else _node_key(str(key))
        if not isinstance(sub, dict):
            msg = f"--params-file {file}: node {name!r} must hold a mapping with 'ros__parameters'"
            raise RosArgumentError(msg)
        if "ros__parameters" in sub:
            params = sub["ros__parameters"]
            if params is None:
                continue
            if not isinstance(params, dict):
                msg = f"--params-file {file}: {name}: 'ros__parameters' must be a mapping"
                raise RosArgumentError(msg)
            _walk_params(params, "", name, file, out)
            rest = {k: v for k, v in sub.items() if k != "ros__parameters"}
            if rest:
                _walk_nodes(rest, name, file, out)
        else:
            _walk_nodes(sub, name, file, out)


def _walk_params(
    params: dict[Any, Any], prefix: str, node: str, file: Path, out: list[ParameterOverride]
) -> None:
    for key, value in params.items():
        name = f"{prefix}.{key}" if prefix else str(key)
        if isinstance(value, dict):
            _walk_params(value, name, node, file, out)
            continue
        where = f"--params-file {file}: {node}: parameter '{name}'"
        out.append(ParameterOverride(node, name, _checked_value(value, where), str(file)))


# --- node name wildcards ----------------------------------------------------------------------


def _pattern_regex(pattern: str) -> re.Pattern[str]:
    tokens = pattern.strip("/").split("/") if pattern.strip("/") else []
    parts = []
    for token in tokens:
        if token == "**":
            parts.append(r"(?:/[^/]+)*")
        else:
            parts.append("/" + re.escape(token).replace(r"\*", "[^/]*"))
    return re.compile("".join(parts) + r"\Z")


def node_name_matches(pattern: str, node_fqn: str) -> bool:
    """Whether a parameters-file node key (``/**``, ``/ns/*``, ``node``) covers ``/ns/node``."""
    return _pattern_regex(_node_key(pattern)).match(node_fqn) is not None
