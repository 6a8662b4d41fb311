"""The *.launch.py text: its structure (ast) and, run against stand-in ``launch`` / ``launch_ros``
modules that record what they are given, the order it starts things in and what its event
handlers do. The shipped launch files are run the same way; with a real launch_ros installed,
they are also loaded by it.
"""

from __future__ import annotations

import ast
import sys
import types
from pathlib import Path
from typing import Any

import pytest
import tomllib

from nutshell.experiment.spec import SCENARIO_DIR, load_experiment, shipped_names
from nutshell.launch import LaunchError, NodeSpec
from nutshell.launch.launch_py import (
    CONSOLE_SCRIPTS,
    GOAL_READY_TOPICS,
    executable_of,
    launch_ros_available,
    scenario_to_launch_py,
)
from nutshell.launch.scenario import Scenario, parse_scenario

REPO = Path(__file__).resolve().parents[2]
LAUNCH_DIR = REPO / "nutshell" / "launch"

SCENARIO: dict[str, Any] = {
    "name": "demo",
    "duration": 12.5,
    "timeout": 40,
    "clock": "wall",
    "env": {"NUTSHELL_BACKEND": "dds"},
    "shutdown": {"sigterm_timeout": 4.0, "sigkill_timeout": 2.5},
    "nodes": [
        {
            "name": "sim_node",
            "module": "sim_node.node",
            "parameters": {"dt": 0.001, "robot": "arm7", "q0": [0.0, 0.9]},
            "params_file": "sim.yaml",
            "required": True,
            "start_after": {"node": "bag_recorder", "matches": "recording /joint_states"},
        },
        {
            "name": "controller_node",
            "module": "controller_node.node",
            "namespace": "arm",
            "remap": {"/effort_command": "/arm/effort_command"},
            "env": {"OMP_NUM_THREADS": "1"},
            "start_after": {"node": "sim_node", "matches": "goal accepted", "timeout": 9},
        },
        {"name": "viewer", "executable": "view", "package": "viewer_pkg", "args": ["-v"]},
        {"name": "helper", "module": "tests.nutshell.launch_fixtures.talker", "args": ["x"]},
    ],
    "recorder": {"output": "runs/demo", "topics": ["/joint_states"]},
    "actions": [
        {"at": 1.0, "goal": ["pose", "--xyz", "0.4", "0", "0.5"]},
        {"at": 1.5, "goal": ["joint", "--positions", "0", "0.9"]},
        {"at": 2.0, "kill": "controller_node"},
        {"at": 3.0, "command": ["echo", "hello"]},
    ],
    "exit_when": [
        {"node_exited": "viewer"},
        {"output": {"node": "sim_node", "matches": "done"}},
    ],
}


def scenario_of(tmp_path: Path, **changes: Any) -> Scenario:
    (tmp_path / "sim.yaml").write_text("sim_node:\n  ros__parameters: {dt: 0.002}\n")
    return parse_scenario({**SCENARIO, **changes}, source="demo.yaml", base_dir=tmp_path)


def generated(tmp_path: Path) -> tuple[str, ast.Module]:
    text = scenario_to_launch_py(scenario_of(tmp_path))
    return text, ast.parse(text)


def calls(tree: ast.AST, name: str) -> list[ast.Call]:
    return [
        node
        for node in ast.walk(tree)
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == name
    ]


def keywords(call: ast.Call) -> dict[str, ast.expr]:
    return {kw.arg: kw.value for kw in call.keywords if kw.arg is not None}


def literal(call: ast.Call) -> dict[str, Any]:
    out = {}
    for key, value in keywords(call).items():
        try:
            out[key] = ast.literal_eval(value)
        except ValueError:
            out[key] = ast.unparse(value)
    return out


# --- stand-ins for launch and launch_ros --------------------------------------------------------


class Entity:
    """Records its arguments (every stand-in class of launch / launch_ros is one)."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        self.args = args
        self.kwargs = kwargs

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.kwargs or self.args})"


class LaunchConfiguration(Entity):
    def perform(self, context: Any) -> str:
        return str(context.launch_configurations[self.args[0]])


STAND_INS = {
    "launch": ["LaunchDescription"],
    "launch.actions": [
        "DeclareLaunchArgument",
        "ExecuteProcess",
        "LogInfo",
        "OpaqueFunction",
        "RegisterEventHandler",
        "SetEnvironmentVariable",
        "Shutdown",
        "TimerAction",
    ],
    "launch.event_handlers": ["OnProcessExit", "OnProcessIO"],
    "launch.substitutions": [],
    "launch_ros": [],
    "launch_ros.actions": ["Node"],
    "launch_ros.substitutions": ["ExecutableInPackage"],
}


@pytest.fixture
def stand_in_launch(monkeypatch: pytest.MonkeyPatch) -> dict[str, type]:
    """Stand-in launch / launch_ros modules in sys.modules; their classes by name."""
    classes: dict[str, type] = {"LaunchConfiguration": LaunchConfiguration}
    for module_name, names in STAND_INS.items():
        module = types.ModuleType(module_name)
        for name in names:
            classes[name] = type(name, (Entity,), {})
            setattr(module, name, classes[name])
        monkeypatch.setitem(sys.modules, module_name, module)
    sys.modules["launch.substitutions"].LaunchConfiguration = LaunchConfiguration  # type: ignore[attr-defined]
    return classes


class Context:
    def __init__(self, is_shutdown: bool = False, **configurations: str) -> None:
        self.is_shutdown = is_shutdown
        self.launch_configurations = configurations


class Exited:
    def __init__(self, returncode: int) -> None:
        self.returncode = returncode


class Printed:
    def __init__(self, text: bytes) -> None:
        self.text = text


def run_generated(text: str) -> list[Any]:
    """The entities of the LaunchDescription the generated file returns (stand-ins active)."""
    namespace: dict[str, Any] = {"__name__": "generated_launch"}
    exec(compile(text, "generated.launch.py", "exec"), namespace)
    description = namespace["generate_launch_description"]()
    assert type(description).__name__ == "LaunchDescription"
    return list(description.args[0])


def of_type(entities: list[Any], name: str) -> list[Any]:
    return [e for e in entities if type(e).__name__ == name]


def named(entities: list[Any], name: str) -> Any:
    (entity,) = [e for e in entities if e.kwargs.get("name") == name]
    return entity


def handlers(entities: list[Any], kind: str) -> list[Any]:
    """The OnProcessExit / OnProcessIO handlers registered by the description."""
    return [
        e.args[0]
        for e in of_type(entities, "RegisterEventHandler")
        if type(e.args[0]).__name__ == kind
    ]


def line_handlers(entities: list[Any], node: str) -> list[Any]:
    """The OnProcessIO handlers watching the output of ``node``, in the description's order."""
    watchers = handlers(entities, "OnProcessIO")
    return [h for h in watchers if h.kwargs["target_action"].kwargs["name"] == node]


def exit_handler(entities: list[Any], name: str) -> Any:
    """The OnProcessExit handler of the process called ``name``."""
    exits = handlers(entities, "OnProcessExit")
    (handler,) = [h for h in exits if h.kwargs["target_action"].kwargs["name"] == name]
    return handler


def handler_of(entities: list[Any], kind: str, target: Any) -> Any:
    (handler,) = [h for h in handlers(entities, kind) if h.kwargs["target_action"] is target]
    return handler


def timer_actions(entities: list[Any]) -> dict[float, list[Any]]:
    return {t.kwargs["period"]: t.kwargs["actions"] for t in of_type(entities, "TimerAction")}


def failure_message(entities: Any) -> str:
    """Run the failure a handler returned (a TimerAction of an OpaqueFunction): its message."""
    (timer,) = entities
    assert timer.kwargs["period"] == 0.0
    (function,) = timer.kwargs["actions"]
    assert function.kwargs["function"](Context(is_shutdown=True)) is None  # quiet at shutdown
    with pytest.raises(RuntimeError) as raised:
        function.kwargs["function"](Context())
    return str(raised.value)


# --- text ----------------------------------------------------------------------------------------


def test_generated_file_is_python_with_only_launch_and_stdlib_imports(tmp_path: Path) -> None:
    text, tree = generated(tmp_path)
    compile(text, "demo.launch.py", "exec")
    modules = {n.module for n in tree.body if isinstance(n, ast.ImportFrom)}
    modules |= {a.name for n in tree.body if isinstance(n, ast.Import) for a in n.names}
    assert modules == {
        "os",
        "re",
        "sys",
        "launch",
        "launch.actions",
        "launch.event_handlers",
        "launch_ros.actions",
        "launch_ros.substitutions",
    }
    functions = [n.name for n in tree.body if isinstance(n, ast.FunctionDef)]
    assert functions[-1] == "generate_launch_description"
    generate = [n for n in tree.body if isinstance(n, ast.FunctionDef)][-1]
    returns = [n for n in ast.walk(generate) if isinstance(n, ast.Return)]
    assert len(returns) == 1
    value = returns[0].value
    assert isinstance(value, ast.Call) and ast.unparse(value.func) == "LaunchDescription"


def test_every_node_becomes_a_launch_ros_node(tmp_path: Path) -> None:
    _, tree = generated(tmp_path)
    nodes = {literal(c)["name"]: literal(c) for c in calls(tree, "Node")}
    assert list(nodes) == ["bag_recorder", "sim_node", "controller_node", "viewer", "helper"]
    sim = nodes["sim_node"]
    assert (sim["package"], sim["executable"], sim["namespace"]) == ("sim_node", "sim_node", "")
    # files first, then the inline dict: launch_ros passes them in order, later wins
    assert sim["parameters"] == [
        str((tmp_path / "sim.yaml").resolve()),
        {"dt": 0.001, "robot": "arm7", "q0": [0.0, 0.9]},
    ]
    assert (sim["output"], sim["sigterm_timeout"], sim["sigkill_timeout"]) == ("screen", "4", "2.5")
    controller = nodes["controller_node"]
    assert controller["namespace"] == "/arm"
    assert controller["remappings"] == [("/effort_command", "/arm/effort_command")]
    assert controller["additional_env"] == {"OMP_NUM_THREADS": "1"}
    assert "parameters" not in controller
    viewer = nodes["viewer"]
    assert (viewer["package"], viewer["executable"], viewer["arguments"]) == (
        "viewer_pkg", "view", ["-v"]
    )  # fmt: skip
    # a module without a console script runs as `python -m MODULE` with ros2 launch's Python
    helper = nodes["helper"]
    assert (helper["executable"], helper["exec_name"], "package" in helper) == (
        "sys.executable", "helper", False
    )  # fmt: skip
    assert helper["arguments"] == ["-m", "tests.nutshell.launch_fixtures.talker", "x"]
    recorder = nodes["bag_recorder"]
    assert (recorder["package"], recorder["executable"]) == ("bags", "bag_recorder")
    # the directory is a variable: computed when the launch starts
    assert recorder["arguments"] == "['/joint_states', '-o', bag_output]"


def test_what_launch_cannot_express_is_said_in_comments(tmp_path: Path) -> None:
    text, _ = generated(tmp_path)
    assert "# at 2 s: kill controller_node (not expressible)" in text
    assert "# the recorder is stopped with the other nodes, not last" in text
    sim_clock = scenario_to_launch_py(scenario_of(tmp_path, clock="sim"))
    assert "# the scenario counts sim time (/clock); TimerAction counts wall time" in sim_clock
    assert "# duration 12.5 s on the sim clock (not expressible" in sim_clock
    assert "TimerAction(period=12.5" not in sim_clock  # a wall timer would cut the run short


def test_executable_node_without_package_cannot_be_generated() -> None:
    with pytest.raises(LaunchError, match=r"node 'x': a launch.py Node needs a ROS package"):
        executable_of(NodeSpec("x", executable="prog"))


def test_console_scripts_are_pyproject_scripts() -> None:
    """Every node module maps to the console script pyproject installs for it (and ros2 run finds
    in lib/<package>/), and every console script that runs a node module is in the table."""
    scripts = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]["scripts"]
    by_module = {target.split(":")[0]: name for name, target in scripts.items()}
    for module, (package, executable) in CONSOLE_SCRIPTS.items():
        assert by_module[module] == executable and module.split(".")[0] == package
    runs_a_node = {m for m in by_module if m.endswith(".node") or m == "bags.recorder"}
    assert runs_a_node <= set(CONSOLE_SCRIPTS)


# --- behaviour, against the stand-ins ------------------------------------------------------------


def test_every_launch_records_into_a_new_directory(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, stand_in_launch: dict[str, type]
) -> None:
    monkeypatch.chdir(tmp_path)
    text = scenario_to_launch_py(scenario_of(tmp_path))
    first = run_generated(text)
    recorder = named(first, "bag_recorder")
    arguments = recorder.kwargs["arguments"]
    bag = Path(arguments[arguments.index("-o") + 1])
    assert bag == tmp_path / "runs" / "demo"
    assert of_type(first, "LogInfo")[0].kwargs["msg"] == f"bag: {bag}"
    bag.mkdir(parents=True)  # what the first run's recorder does
    second = named(run_generated(text), "bag_recorder").kwargs["arguments"]
    assert second[second.index("-o") + 1] == f"{bag}-2"


def test_recorder_starts_first_and_start_after_waits_for_its_line(
    tmp_path: Path, stand_in_launch: dict[str, type]
) -> None:
    entities = run_generated(scenario_to_launch_py(scenario_of(tmp_path)))
    nodes = of_type(entities, "Node")
    # started at once, in order: the recorder first; the start_after nodes are not among them
    assert [n.kwargs["name"] for n in nodes] == ["bag_recorder", "viewer", "helper"]
    assert of_type(entities, "SetEnvironmentVariable")[0].args == ("NUTSHELL_BACKEND", "dds")
    recorder = nodes[0]
    watch = handler_of(entities, "OnProcessIO", recorder)
    on_stderr, on_stdout = watch.kwargs["on_stderr"], watch.kwargs["on_stdout"]
    assert on_stderr(Printed(b"[INFO] [bag_recorder]: recording /joint")) is None
    assert on_stdout(Printed(b"_states\n")) is None  # another stream: not the same line
    started = on_stderr(Printed(b"_states [sensor_msgs/msg/JointState]\r\nnext"))
    (sim_node,) = started
    assert sim_node.kwargs["name"] == "sim_node"
    assert on_stderr(Printed(b"recording /joint_states\n")) is None  # once only
    # the timeout check: nothing once started
    timers = timer_actions(entities)
    (check,) = timers[30.0]  # start_after's default timeout
    assert check.kwargs["function"](Context()) is None


def test_start_after_fails_the_launch_when_the_line_never_comes(
    tmp_path: Path, stand_in_launch: dict[str, type]
) -> None:
    entities = run_generated(scenario_to_launch_py(scenario_of(tmp_path)))
    (check,) = timer_actions(entities)[9]  # the controller's start_after timeout
    assert failure_message(check.kwargs["function"](Context())) == (
        "node 'controller_node' never started: sim_node printed no line matching "
        "'goal accepted' within 9 s"
    )
    # too late: the line no longer starts it
    watch = line_handlers(entities, "sim_node")[0]  # the controller's start_after
    assert watch.kwargs["on_stdout"](Printed(b"goal accepted\n")) is None


def test_goals_wait_until_their_receiver_publishes(
    tmp_path: Path, stand_in_launch: dict[str, type]
) -> None:
    entities = run_generated(scenario_to_launch_py(scenario_of(tmp_path)))
    timers = timer_actions(entities)
    for at, kind, label in ((1.0, "pose", "goal_0"), (1.5, "joint", "goal_1")):
        (ready,) = timers[at]
        assert ready.kwargs["cmd"][1:] == ["topic", "echo", GOAL_READY_TOPICS[kind], "--once"]
        executable = ready.kwargs["cmd"][0]
        assert executable.kwargs == {"package": "nutshell", "executable": "nutshell"}
        on_exit = handler_of(entities, "OnProcessExit", ready).kwargs["on_exit"]
        (goal,) = on_exit(Exited(0), Context())
        assert goal.kwargs["name"] == label and goal.kwargs["cmd"][1:3] == ["goal", kind]
        assert goal not in entities and all(goal not in a for a in timers.values())
        assert on_exit(Exited(0), Context(is_shutdown=True)) is None
        message = failure_message(on_exit(Exited(1), Context()))
        assert message == f"{label}: waiting for {GOAL_READY_TOPICS[kind]} exited with code 1"
        # the goal's own exit: nothing on success, a failure otherwise
        goal_exit = handler_of(entities, "OnProcessExit", goal).kwargs["on_exit"]
        assert goal_exit(Exited(0), Context()) == []
        assert failure_message(goal_exit(Exited(2), Context())) == (
            f"action {label} exited with code 2"
        )
    goal = on_exit(Exited(0), Context())[0]
    assert goal.kwargs["cmd"][1:] == ["goal", "joint", "--positions", "0", "0.9"]
    (command,) = timers[3.0]
    assert command.kwargs["cmd"] == ["echo", "hello"]


def test_a_required_node_ends_the_launch_and_fails_it_unless_it_exits_0(
    tmp_path: Path, stand_in_launch: dict[str, type]
) -> None:
    entities = run_generated(scenario_to_launch_py(scenario_of(tmp_path)))
    on_exit = exit_handler(entities, "sim_node").kwargs["on_exit"]
    (shutdown,) = on_exit(Exited(0), Context())
    assert shutdown.kwargs == {"reason": "required node sim_node exited"}
    assert failure_message(on_exit(Exited(1), Context())) == (
        "required node sim_node exited with code 1"
    )
    assert on_exit(Exited(-2), Context(is_shutdown=True)) is None  # stopped by the shutdown
    exits = [h.kwargs["target_action"].kwargs["name"] for h in handlers(entities, "OnProcessExit")]
    assert "controller_node" not in exits  # not required


def test_exit_conditions_duration_and_timeout(
    tmp_path: Path, stand_in_launch: dict[str, type]
) -> None:
    entities = run_generated(scenario_to_launch_py(scenario_of(tmp_path)))
    viewer = named(of_type(entities, "Node"), "viewer")
    on_exit = handler_of(entities, "OnProcessExit", viewer).kwargs["on_exit"]
    (shutdown,) = on_exit(Exited(0), Context())
    assert shutdown.kwargs == {"reason": "viewer exited"}
    assert failure_message(on_exit(Exited(3), Context())) == "node viewer exited with code 3"
    _start_controller, exit_when = line_handlers(entities, "sim_node")
    assert exit_when.kwargs["on_stdout"](Printed(b"not yet\n")) is None
    (done,) = exit_when.kwargs["on_stdout"](Printed(b"all done\n"))
    assert done.kwargs == {"reason": "sim_node printed a line matching 'done'"}
    timers = timer_actions(entities)
    (duration,) = timers[12.5]
    assert duration.kwargs == {"reason": "duration 12.5 s reached"}
    (timeout,) = timers[40]
    assert failure_message([timeout]) == (
        "timeout: the scenario did not end within 40 s (wall)"
    )


# --- the shipped scenarios and launch files ------------------------------------------------------


def shipped_runs() -> list[tuple[str, str]]:
    return [(name, run) for name in shipped_names() for run in load_experiment(name).run_names()]


@pytest.mark.parametrize(("name", "run"), shipped_runs())
def test_shipped_scenarios_start_in_nutshell_launch_order(
    name: str, run: str, tmp_path: Path, stand_in_launch: dict[str, type]
) -> None:
    """Each run of each shipped scenario: the recorder starts first, the simulator only after the
    recorder's line and holds t_0 until the recorder subscribed (wait_for_subscribers counts it),
    every goal only after its receiver is ready, and every run has its own bag directory."""
    experiment = load_experiment(name)
    (spec,) = experiment.select([run])
    scenario = experiment.scenario(spec, tmp_path / "bags" / run)
    text = scenario_to_launch_py(scenario)
    assert "may miss the first states" not in text
    entities = run_generated(text)
    started = [n.kwargs["name"] for n in of_type(entities, "Node")]
    assert started[0] == "bag_recorder" and "sim_node" not in started
    assert scenario.start_after["sim_node"].node == "bag_recorder"
    (sim_spec,) = [s for s in scenario.nodes if s.name == "sim_node"]
    subscribers = 1 + sum(  # the recorder, and every other node (each reads /joint_states)
        1 for s in scenario.nodes if s.name != "sim_node"
    )
    assert sim_spec.parameters["wait_for_subscribers"] == subscribers
    for action in scenario.actions:
        (ready,) = timer_actions(entities)[action.at]
        assert ready.kwargs["cmd"][1:3] == ["topic", "echo"]
    arguments = named(of_type(entities, "Node"), "bag_recorder").kwargs["arguments"]
    assert arguments[arguments.index("-o") + 1] == str(tmp_path / "bags" / run)


def test_a_simulator_without_wait_for_subscribers_is_noted(tmp_path: Path) -> None:
    text = scenario_to_launch_py(scenario_of(tmp_path))
    assert "# sim_node has no wait_for_subscribers parameter: the recorder may miss" in text


def test_one_shipped_launch_file_per_scenario() -> None:
    files = sorted(p.name for p in LAUNCH_DIR.glob("*.launch.py"))
    assert files == sorted(f"{p.stem}.launch.py" for p in SCENARIO_DIR.glob("*.yaml"))
    for name in shipped_names():
        tree = ast.parse((LAUNCH_DIR / f"{name}.launch.py").read_text())
        (call,) = calls(tree, "experiment_launch_description")
        assert [ast.literal_eval(a) for a in call.args] == [name]


def test_shipped_launch_file_generates_the_run_at_launch_time(
    tmp_path: Path, stand_in_launch: dict[str, type]
) -> None:
    import importlib.util

    file = LAUNCH_DIR / "tracking.launch.py"
    spec = importlib.util.spec_from_file_location("tracking_launch", file)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    description = module.generate_launch_description()
    run_argument, root_argument, opaque = description.args[0]
    runs = load_experiment("tracking").run_names()
    assert run_argument.args == ("run",) and run_argument.kwargs["choices"] == runs
    assert run_argument.kwargs["default_value"] == runs[0]
    assert (root_argument.args, root_argument.kwargs["default_value"]) == (("root",), "runs")
    context = Context(run="ff_heavy", root=str(tmp_path))
    (generated_description,) = opaque.kwargs["function"](context)
    entities = list(generated_description.args[0])
    recorder = named(of_type(entities, "Node"), "bag_recorder")
    arguments = recorder.kwargs["arguments"]
    bag = Path(arguments[arguments.index("-o") + 1])
    assert bag.parent.parent == tmp_path and bag.name == "ff_heavy"  # ROOT/<timestamp>/<run>
    (plan_accepted,) = line_handlers(entities, "trajectory_node")
    (node,) = plan_accepted.kwargs["on_stdout"](Printed(b"goal accepted: 'quintic'\n"))
    assert node.kwargs["name"] == "controller_node"
    assert node.kwargs["parameters"][0]["model_mass_scale"] == 1.2  # the run's parameters


def test_generated_and_shipped_files_load_under_launch_ros_when_installed(tmp_path: Path) -> None:
    if not launch_ros_available():
        pytest.skip("launch/launch_ros not importable (no ROS 2 install): checked on stand-ins")
    import importlib.util

    from launch import LaunchDescription

    path = tmp_path / "demo.launch.py"
    path.write_text(scenario_to_launch_py(scenario_of(tmp_path)))
    for file in (path, LAUNCH_DIR / "demo.launch.py"):
        spec = importlib.util.spec_from_file_location(file.stem.replace(".", "_"), file)
        assert spec is not None and spec.loader is not None
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        assert isinstance(module.generate_launch_description(), LaunchDescription)
