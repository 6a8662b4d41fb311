"""The --ros-args command line and ROS 2 parameters files."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from ros_runtime.arguments import (
    load_params_file,
    node_name_matches,
    parse_ros_args,
    remove_ros_args,
)
from ros_runtime.errors import RosArgumentError
from ros_runtime.names import RemapRule


def test_parameter_values_are_yaml_typed() -> None:
    args = parse_ros_args(
        [
            "prog",
            "--ros-args",
            "-p",
            "dt:=0.001",
            "-p",
            "n:=7",
            "-p",
            "on:=true",
            "-p",
            "name:=arm7",
            "-p",
            "q:=[0.0, 0.9]",
            "-p",
            "sim_node:only:=1",
        ]
    )
    values = args.parameters_for("/sim_node")
    assert values == {"dt": 0.001, "n": 7, "on": True, "name": "arm7", "q": [0.0, 0.9], "only": 1}
    assert "only" not in args.parameters_for("/other")
    assert args.unparsed == ["prog"]


def test_sections_end_at_double_dash_and_program_args_survive() -> None:
    argv = ["prog", "--ros-args", "-r", "a:=b", "--", "--mine", "x", "--ros-args", "-p", "k:=1"]
    args = parse_ros_args(argv)
    assert args.unparsed == ["prog", "--mine", "x"]
    assert args.remaps == [RemapRule("a", "b")]
    assert remove_ros_args(argv) == ["prog", "--mine", "x"]


def test_remaps_with_node_prefix_and_special_names() -> None:
    args = parse_ros_args(
        ["--ros-args", "-r", "__ns:=/robot", "-r", "sim_node:__node:=sim", "--remap", "x:=y"]
    )
    assert args.remaps == [
        RemapRule("__ns", "/robot"),
        RemapRule("__node", "sim", node="sim_node"),
        RemapRule("x", "y"),
    ]


@pytest.mark.parametrize(
    ("argv", "why"),
    [
        (["--ros-args", "-p", "dt=1"], "expected 'name:=value'"),
        (["--ros-args", "-p"], "needs a value"),
        (["--ros-args", "--bogus", "1"], "unknown ROS argument '--bogus'"),
        (["--ros-args", "-p", "x:=[1, a]"], "mixes element types"),
        (["--ros-args", "-p", "x:=[]"], "empty list"),
        (["--ros-args", "-p", "x:={a: 1}"], "mapping"),
        (["--ros-args", "--log-level", "LOUD"], "level must be one of"),
    ],
)
def test_bad_command_lines(argv: list[str], why: str) -> None:
    with pytest.raises(RosArgumentError, match=why):
        parse_ros_args(argv)


def test_params_file_wildcards_nesting_and_order(tmp_path: Path) -> None:
    file = tmp_path / "params.yaml"
    file.write_text(
        "/**:\n"
        "  ros__parameters:\n"
        "    use_sim_time: true\n"
        "    dt: 0.01\n"
        "sim_node:\n"
        "  ros__parameters:\n"
        "    dt: 0.001\n"
        "    gains:\n"
        "      kp: [100.0, 50.0]\n"
        "robot:\n"
        "  controller_node:\n"
        "    ros__parameters:\n"
        "      mode: pd\n"
        "/robot/*:\n"
        "  ros__parameters:\n"
        "    robot: arm7\n",
        encoding="utf-8",
    )
    args = parse_ros_args(["--ros-args", "--params-file", str(file), "-p", "dt:=0.5"])
    sim = args.parameters_for("/sim_node")
    assert sim == {"use_sim_time": True, "dt": 0.5, "gains.kp": [100.0, 50.0]}
    ctrl = args.parameters_for("/robot/controller_node")
    assert ctrl == {"use_sim_time": True, "dt": 0.5, "mode": "pd", "robot": "arm7"}
    # without the -p, the file's node entry overrides the earlier /** entry
    only_file = parse_ros_args(["--ros-args", "--params-file", str(file)])
    assert only_file.parameters_for("/sim_node")["dt"] == 0.001
    assert only_file.parameters_for("/other")["dt"] == 0.01


def _launch_ros_params_file(tmp_path: Path, key: str, params: dict[str, object]) -> Path:
    """A parameters file as launch_ros writes one for ``Node(parameters=[{...}])``
    (launch_ros/actions/node.py ``_create_params_file_from_dict``: ``yaml.dump`` of
    ``{<node name or '/**'>: {'ros__parameters': params}}``, lists normalised to tuples)."""
    file = tmp_path / "launch_params_x"
    with file.open("w", encoding="utf-8") as h:
        yaml.dump({key: {"ros__parameters": params}}, h, default_flow_style=False)
    return file


def test_params_file_written_by_launch_ros_loads_as_rclpy_loads_it(tmp_path: Path) -> None:
    params = {
        "robot": "arm7",
        "dt": 0.001,
        "steps": 3,
        "use_sim_time": True,
        "q0": (0.0, 0.9, 0.0),
        "names": ("a", "b"),
        "gains": {"kp": (100.0, 50.0)},
    }
    file = _launch_ros_params_file(tmp_path, "/**", params)
    assert "!!python/tuple" in file.read_text()  # the tag our YAML loading refused (issue 13)
    args = parse_ros_args(["--ros-args", "--params-file", str(file)])
    assert args.parameters_for("/sim_node") == {
        "robot": "arm7",
        "dt": 0.001,
        "steps": 3,
        "use_sim_time": True,
        "q0": [0.0, 0.9, 0.0],
        "names": ["a", "b"],
        "gains.kp": [100.0, 50.0],
    }
    named = _launch_ros_params_file(tmp_path, "/ns/sim_node", {"dt": 0.002})
    args = parse_ros_args(["--ros-args", "--params-file", str(named)])
    assert args.parameters_for("/ns/sim_node") == {"dt": 0.002}
    assert args.parameters_for("/sim_node") == {}


def test_parameter_rules_written_by_launch_ros() -> None:
    # launch_ros turns Parameter('name', value) into -p name:=<yaml.dump(value)>
    rules = [f"k{i}:={yaml.dump(v)}" for i, v in enumerate([(1.0, 2.0), "text", 3])]
    args = parse_ros_args(["--ros-args", *[x for r in rules for x in ("-p", r)]])
    assert args.parameters_for("/n") == {"k0": [1.0, 2.0], "k1": "text", "k2": 3}


def test_tags_are_ignored_never_executed(tmp_path: Path) -> None:
    file = tmp_path / "tagged.yaml"
    file.write_text(
        "n:\n  ros__parameters:\n"
        "    cmd: !!python/object/apply:os.system ['exit 3']\n"
        "    s: !!python/str '5'\n"
        "    f: !custom 2.5\n",
        encoding="utf-8",
    )
    assert parse_ros_args(["--ros-args", "--params-file", str(file)]).parameters_for("/n") == {
        "cmd": ["exit 3"],
        "s": "5",
        "f": 2.5,
    }


def test_params_file_errors(tmp_path: Path) -> None:
    missing = tmp_path / "nope.yaml"
    with pytest.raises(RosArgumentError, match=r"nope\.yaml: cannot read"):
        load_params_file(missing)
    bad = tmp_path / "bad.yaml"
    bad.write_text("node: 3\n", encoding="utf-8")
    with pytest.raises(RosArgumentError, match="node '/node' must hold a mapping"):
        load_params_file(bad)
    broken = tmp_path / "broken.yaml"
    broken.write_text("a: [1,\n", encoding="utf-8")
    with pytest.raises(RosArgumentError, match="not valid YAML"):
        load_params_file(broken)
    empty = tmp_path / "empty.yaml"
    empty.write_text("n:\n  ros__parameters:\n    x: []\n", encoding="utf-8")
    with pytest.raises(RosArgumentError, match="parameter 'x': an empty list"):
        load_params_file(empty)


@pytest.mark.parametrize(
    ("pattern", "fqn", "expected"),
    [
        ("/**", "/a/b/c", True),
        ("sim_node", "/sim_node", True),
        ("sim_node", "/ns/sim_node", False),
        ("/ns/*", "/ns/sim_node", True),
        ("/ns/*", "/ns/deeper/sim_node", False),
        ("/**/sim_node", "/a/b/sim_node", True),
        ("/**/sim_node", "/sim_node", True),
        ("/sim_*", "/sim_node", True),
    ],
)
def test_node_name_wildcards(pattern: str, fqn: str, expected: bool) -> None:
    assert node_name_matches(pattern, fqn) is expected


def test_log_flags() -> None:
    args = parse_ros_args(["--ros-args", "--disable-rosout-logs", "--enable-stdout-logs"])
    assert not args.enabled("rosout")
    assert args.enabled("stdout") and args.enabled("external_lib")
