"""A scenario as a ROS 2 ``*.launch.py`` file (``launch`` + ``launch_ros``), for ``ros2 launch``.

`scenario_to_launch_py` is text generation only: it needs neither rclpy nor launch_ros here, and
the file it writes imports only ``launch``, ``launch_ros`` and the standard library. The
shipped launch files (``nutshell/launch/*.launch.py``, installed to ``share/nutshell/launch/``)
generate that text from the scenario YAML when ``ros2 launch`` loads them
(`experiment_launch_description`), so the YAML stays the one definition. The mapping:

- each node -> ``launch_ros.actions.Node(package, executable, name, namespace,
  parameters=[FILE..., {inline}], remappings, arguments, additional_env, output='screen',
  sigterm_timeout, sigkill_timeout)`` (launch_ros passes the parameters in list order, so the
  inline dict wins as in ours); a ``module`` node runs its console script (`CONSOLE_SCRIPTS`),
  any other module ``python -m MODULE`` with the Python of ``ros2 launch``;
- ``required`` -> its exit (``OnProcessExit``) shuts the launch down, a failure unless the
  exit code is 0; the scenario ``env`` -> ``SetEnvironmentVariable``;
- the recorder's bag directory is computed when the launch starts (``unique_directory``: the
  scenario's output, else ``-2``, ``-3``, ...): every run records into a new directory, and the
  launch logs ``bag: DIR`` first;
- ``start_after: {node, matches, timeout}`` -> the node starts once that node printed a line
  matching the pattern (``OnProcessIO``, the condition ``nutshell launch`` evaluates), or the
  launch fails after ``timeout``; so the simulator waits for the recorder and the controller
  for the accepted plan, as in ``nutshell launch``;
- ``goal`` actions -> after ``at`` seconds, ``nutshell topic echo TOPIC --once`` waits until the
  goal's receiver publishes from a measured state (`GOAL_READY_TOPICS`: ik_node's ``/ee_pose``
  for a pose goal, trajectory_node's ``/desired_state`` for a joint goal), then its exit
  (``OnProcessExit``, not log text) starts ``nutshell goal ...`` (which itself waits for its
  subscriber); ``command`` actions -> ``TimerAction(at, [ExecuteProcess(cmd)])``;
- ``exit_when``: ``node_exited`` -> ``OnProcessExit`` -> ``Shutdown`` (exit code 0) or a
  failure; ``output`` -> the first matching line -> ``Shutdown``;
- ``duration`` on the wall clock -> ``TimerAction(duration, [Shutdown()])``; the wall
  ``timeout`` -> a failure after that many seconds.

A failure (a goal or command that exits non-zero, a ``start_after`` or the wall timeout
expiring, a required or ``node_exited`` node exiting non-zero) ends the launch at once with
exit code 1: an exception is the only thing that makes ``ros2 launch`` exit non-zero
(``nutshell launch`` runs on to the end and then exits 1, or 124 for the timeout).

Not expressible and left as comments: ``kill``/``restart`` actions, the ``duration`` of a
sim-clock scenario (``TimerAction`` counts wall time; the simulator's own ``duration``
parameter ends such runs: it is a required node), the recorder being stopped last (ros2
launch stops every process at once).
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

from nutshell.launch.errors import LaunchError
from nutshell.launch.node_spec import NodeSpec
from nutshell.launch.scenario import Action, Scenario

# module -> (package, console script): the [project.scripts] of pyproject.toml that run nodes
CONSOLE_SCRIPTS: dict[str, tuple[str, str]] = {
    "sim_node.node": ("sim_node", "sim_node"),
    "trajectory_node.node": ("trajectory_node", "trajectory_node"),
    "controller_node.node": ("controller_node", "controller_node"),
    "ik_node.node": ("ik_node", "ik_node"),
    "bags.recorder": ("bags", "bag_recorder"),
    "nutshell.setpoint_node": ("nutshell", "setpoint_node"),
}
# `nutshell goal KIND`: the topic its receiver publishes once it has a measured state to plan
# from (ik_node: /ee_pose from every /joint_states; trajectory_node: /desired_state)
GOAL_READY_TOPICS = {"pose": "/ee_pose", "joint": "/desired_state"}
BAG_OUTPUT = "bag_output"  # the variable holding the recorder's directory, set at launch time
_INDENT = "    "

# Defined in every generated file (only launch and the standard library).
_HELPERS = '''
NUTSHELL = ExecutableInPackage(package='nutshell', executable='nutshell')


def unique_directory(path):
    """``path``, else ``path-2``, ``path-3``, ...: the first that does not exist yet."""
    candidate, number = path, 1
    while os.path.exists(candidate):
        number += 1
        candidate = f'{path}-{number}'
    return candidate


def failure(message):
    """End the launch now with exit code 1 (ros2 launch exits non-zero on an exception only).

    Raised from a timer of its own, so no other handler of the event at hand is skipped.
    """

    def fail(context):
        if not context.is_shutdown:
            raise RuntimeError(message)

    return TimerAction(period=0.0, actions=[OpaqueFunction(function=fail)])


def after_exit(process, actions, what):
    """``actions`` once ``process`` exited with code 0, a failure for another code."""

    def on_exit(event, context):
        if context.is_shutdown:
            return None
        if event.returncode != 0:
            return [failure(f'{what} exited with code {event.returncode}')]
        return actions

    return RegisterEventHandler(OnProcessExit(target_action=process, on_exit=on_exit))


def when_printed(process, pattern, actions):
    """(handler, state): ``actions`` once ``process`` printed a line matching ``pattern``."""
    regex = re.compile(pattern)
    state = {'matched': False}

    def watcher():
        partial = ['']

        def on_output(event):
            if state['matched']:
                return None
            lines = (partial[0] + event.text.decode(errors='replace')).split('\\n')
            partial[0] = lines.pop()
            if any(regex.search(line.rstrip('\\r')) for line in lines):
                state['matched'] = True
                return actions
            return None

        return on_output

    handler = OnProcessIO(target_action=process, on_stdout=watcher(), on_stderr=watcher())
    return RegisterEventHandler(handler), state


def start_after(node, process, pattern, timeout, what):
    """Start ``node`` once ``process`` printed a line matching ``pattern``, else fail."""
    handler, state = when_printed(process, pattern, [node])

    def check(context):
        if not state['matched'] and not context.is_shutdown:
            state['matched'] = True
            return [failure(f'{what} within {timeout:g} s')]
        return None

    return [handler, TimerAction(period=timeout, actions=[OpaqueFunction(function=check)])]
'''


def console_script(module: str) -> tuple[str, str] | None:
    """(package, executable) of the console script that runs ``module``, if there is one."""
    return CONSOLE_SCRIPTS.get(module)


def executable_of(spec: NodeSpec) -> tuple[str, str]:
    """(package, executable) of ``spec`` for ``launch_ros.actions.Node``.

    A module without a console script has none (it runs as ``python -m MODULE``).
    """
    if spec.module is not None:
        script = console_script(spec.module)
        if script is None:
            raise LaunchError(f"node {spec.name!r}: module {spec.module!r} has no console script")
        return script
    assert spec.executable is not None
    if spec.package is None:
        raise LaunchError(
            f"node {spec.name!r}: a launch.py Node needs a ROS package; give 'package' for "
            f"executable {spec.executable!r}"
        )
    return spec.package, spec.executable


def variable_name(spec: NodeSpec) -> str:
    """The Python variable holding ``spec``'s Node action (never a keyword or an import)."""
    return f"node_{spec.name}"


def _arguments(values: list[str], recorder: bool) -> str:
    """The list of ``arguments`` as code; the recorder's ``-o DIR`` becomes ``bag_output``."""
    items = [repr(value) for value in values]
    if recorder:
        index = values.index("-o") + 1
        items[index] = BAG_OUTPUT
    return "[" + ", ".join(items) + "]"


def _node_call(spec: NodeSpec, scenario: Scenario) -> str:
    recorder = scenario.recorder is not None and spec.name == scenario.recorder.name
    arguments = list(spec.args)
    script = None if spec.module is None else console_script(spec.module)
    fields: list[tuple[str, str]] = []
    if spec.module is not None and script is None:
        fields.append(("executable", "sys.executable"))
        fields.append(("exec_name", repr(spec.name)))
        arguments = ["-m", spec.module, *arguments]
    else:
        package, executable = executable_of(spec)
        fields += [("package", repr(package)), ("executable", repr(executable))]
    fields += [("name", repr(spec.name)), ("namespace", repr(spec.namespace))]
    parameters: list[str] = [repr(path) for path in spec.params_files]
    if spec.parameters:
        parameters.append(repr(dict(spec.parameters)))
    if parameters:
        fields.append(("parameters", "[" + ", ".join(parameters) + "]"))
    if spec.remaps:
        fields.append(("remappings", repr([tuple(pair) for pair in spec.remaps])))
    if arguments:
        fields.append(("arguments", _arguments(arguments, recorder)))
    if spec.env:
        fields.append(("additional_env", repr(dict(spec.env))))
    fields.append(("output", repr("screen")))
    fields.append(("sigterm_timeout", repr(f"{scenario.sigterm_timeout:g}")))
    fields.append(("sigkill_timeout", repr(f"{scenario.sigkill_timeout:g}")))
    body = "".join(f"{_INDENT * 2}{key}={value},\n" for key, value in fields)
    return f"Node(\n{body}{_INDENT})"


def _goal_actions(action: Action) -> tuple[list[str], list[str], str | None]:
    """(definitions, launch entries, note) of a goal action (see the module docstring)."""
    argv = ["NUTSHELL", *(repr(arg) for arg in action.argv[3:])]  # python -m nutshell goal ...
    goal = f"action_{action.label}"
    definitions = [
        f"{goal} = ExecuteProcess(cmd=[{', '.join(argv)}], name={action.label!r}, "
        "output='screen')"
    ]
    outcome = f"after_exit({goal}, [], {f'action {action.label}'!r})"
    topic = GOAL_READY_TOPICS.get(action.argv[4]) if len(action.argv) > 4 else None
    if topic is None:
        entry = f"TimerAction(period={action.at!r}, actions=[{goal}])"
        return definitions, [entry, outcome], f"{action.label}: sent at {action.at:g} s"
    ready = f"ready_{action.label}"
    definitions.append(
        f"{ready} = ExecuteProcess(cmd=[NUTSHELL, 'topic', 'echo', {topic!r}, '--once'], "
        f"name={f'{action.label}_ready'!r}, output='log')"
    )
    what = f"{action.label}: waiting for {topic}"
    entries = [
        f"TimerAction(period={action.at!r}, actions=[{ready}])",
        f"after_exit({ready}, [{goal}], {what!r})",
        outcome,
    ]
    return definitions, entries, None


def scenario_to_launch_py(scenario: Scenario) -> str:
    """The text of a ``*.launch.py`` equivalent to ``scenario`` (see the module docstring)."""
    nodes = scenario.all_nodes()
    by_name = {spec.name: spec for spec in nodes}
    lines = [
        f'"""Generated by nutshell from scenario {scenario.name!r} ({scenario.source}).',
        "",
        "Run with: ros2 launch <this file>. Regenerate instead of editing; the mapping:",
        "nutshell.launch.launch_py.",
        '"""',
        "",
        "import os",
        "import re",
        "import sys",
        "",
        "from launch import LaunchDescription",
        "from launch.actions import (",
        f"{_INDENT}ExecuteProcess,",
        f"{_INDENT}LogInfo,",
        f"{_INDENT}OpaqueFunction,",
        f"{_INDENT}RegisterEventHandler,",
        f"{_INDENT}SetEnvironmentVariable,",
        f"{_INDENT}Shutdown,",
        f"{_INDENT}TimerAction,",
        ")",
        "from launch.event_handlers import OnProcessExit, OnProcessIO",
        "from launch_ros.actions import Node",
        "from launch_ros.substitutions import ExecutableInPackage",
        *_HELPERS.split("\n"),
        "",
        "def generate_launch_description():",
    ]
    entries: list[str] = [
        f"SetEnvironmentVariable({key!r}, {value!r})" for key, value in scenario.env.items()
    ]
    if scenario.recorder is not None:
        output = scenario.recorder.output
        lines.append(f"{_INDENT}{BAG_OUTPUT} = unique_directory(os.path.abspath({output!r}))")
        entries.append(f"LogInfo(msg='bag: ' + {BAG_OUTPUT})")
    for spec in nodes:
        lines.append(f"{_INDENT}{variable_name(spec)} = {_node_call(spec, scenario)}")
    notes: list[str] = []
    for spec in nodes:
        start = scenario.start_after.get(spec.name)
        if start is None:
            entries.append(variable_name(spec))
            continue
        what = (
            f"node {spec.name!r} never started: {start.node} printed no line matching "
            f"{start.pattern.pattern!r}"
        )
        entries.append(
            f"*start_after({variable_name(spec)}, {variable_name(by_name[start.node])}, "
            f"{start.pattern.pattern!r}, {start.timeout!r}, {what!r})"
        )
    for spec in nodes:
        if spec.required:
            reason = f"required node {spec.name} exited"
            entries.append(
                f"after_exit({variable_name(spec)}, [Shutdown(reason={reason!r})], "
                f"{f'required node {spec.name}'!r})"
            )
    printers = {spec.name: variable_name(spec) for spec in nodes}
    for action in scenario.actions:
        if action.kind == "goal":
            definitions, goal_entries, note = _goal_actions(action)
            lines += [f"{_INDENT}{line}" for line in definitions]
            entries += goal_entries
            if note is not None:
                notes.append(f"{note} (no readiness topic for this goal)")
            printers[action.label] = f"action_{action.label}"
        elif action.kind == "command":
            variable = f"action_{action.label}"
            lines.append(
                f"{_INDENT}{variable} = ExecuteProcess(cmd={list(action.argv)!r}, "
                f"name={action.label!r}, output='screen')"
            )
            entries.append(f"TimerAction(period={action.at!r}, actions=[{variable}])")
            entries.append(f"after_exit({variable}, [], {f'action {action.label}'!r})")
            printers[action.label] = variable
        else:
            notes.append(f"at {action.at:g} s: {action.kind} {action.node} (not expressible)")
    for condition in scenario.exit_when:
        if condition.kind == "node_exited":
            reason = f"{condition.node} exited"
            entries.append(
                f"after_exit({variable_name(by_name[condition.node])}, "
                f"[Shutdown(reason={reason!r})], {f'node {condition.node}'!r})"
            )
        else:
            assert condition.pattern is not None
            reason = f"{condition.node} printed a line matching {condition.pattern.pattern!r}"
            entries.append(
                f"when_printed({printers[condition.node]}, {condition.pattern.pattern!r}, "
                f"[Shutdown(reason={reason!r})])[0]"
            )
    if scenario.duration is not None:
        if scenario.clock == "wall":
            reason = f"duration {scenario.duration:g} s reached"
            entries.append(
                f"TimerAction(period={scenario.duration!r}, "
                f"actions=[Shutdown(reason={reason!r})])"
            )
        else:
            notes.append(
                f"duration {scenario.duration:g} s on the sim clock (not expressible: "
                "TimerAction counts wall time; a required node's exit ends the run)"
            )
    if scenario.timeout is not None:
        message = f"timeout: the scenario did not end within {scenario.timeout:g} s (wall)"
        entries.append(
            f"TimerAction(period={scenario.timeout!r}, actions=[failure({message!r})])"
        )
    if scenario.clock == "sim" and any(a.at > 0 for a in scenario.actions):
        notes.append("the scenario counts sim time (/clock); TimerAction counts wall time")
    if scenario.recorder is not None:
        notes.append("the recorder is stopped with the other nodes, not last")
        notes += _first_sample_notes(scenario)
    for note in notes:
        lines.append(f"{_INDENT}# {note}")
    lines.append(f"{_INDENT}return LaunchDescription([")
    lines += [f"{_INDENT * 2}{entry}," for entry in entries]
    lines.append(f"{_INDENT}])")
    return "\n".join(lines) + "\n"


def _first_sample_notes(scenario: Scenario) -> list[str]:
    """What to say when a simulator could step before the recorder has /joint_states."""
    return [
        f"{spec.name} has no wait_for_subscribers parameter: the recorder may miss the first "
        "states"
        for spec in scenario.nodes
        if spec.module == "sim_node.node" and not spec.parameters.get("wait_for_subscribers")
    ]


def launch_description_of(scenario: Scenario) -> Any:
    """The ``LaunchDescription`` of ``scenario``: its generated file, run (needs launch_ros)."""
    text = scenario_to_launch_py(scenario)
    namespace: dict[str, Any] = {"__name__": f"nutshell_scenario_{scenario.name}"}
    exec(compile(text, f"<{scenario.name}.launch.py>", "exec"), namespace)
    return namespace["generate_launch_description"]()


def experiment_launch_description(name: str) -> Any:
    """What the shipped ``<name>.launch.py`` returns: nutshell/scenarios/<name>.yaml, generated
    when ``ros2 launch`` runs it.

    Launch arguments: ``run:=RUN`` (one of the experiment's runs, default the first) and
    ``root:=DIR`` (default ``runs``): the bag goes to ``DIR/<timestamp>/<run>``, as
    ``nutshell demo`` and ``nutshell experiment`` write it.
    """
    from launch import LaunchDescription
    from launch.actions import DeclareLaunchArgument, OpaqueFunction
    from launch.substitutions import LaunchConfiguration

    from nutshell.experiment.spec import load_experiment

    experiment = load_experiment(name)
    runs = experiment.run_names()

    def generate(context: Any) -> list[Any]:
        (run,) = experiment.select([LaunchConfiguration("run").perform(context)])
        root = Path(LaunchConfiguration("root").perform(context))
        stamp = time.strftime("%Y%m%d-%H%M%S")
        return [launch_description_of(experiment.scenario(run, root / stamp / run.name))]

    return LaunchDescription(
        [
            DeclareLaunchArgument(
                "run",
                default_value=runs[0],
                choices=runs,
                description=f"the run of {experiment.source.name} to launch",
            ),
            DeclareLaunchArgument(
                "root", default_value="runs", description="bags go to ROOT/<timestamp>/<run>"
            ),
            OpaqueFunction(function=generate),
        ]
    )


def launch_ros_available() -> bool:
    """Whether ``launch`` and ``launch_ros`` import here (a sourced ROS 2 install)."""
    try:
        import launch  # noqa: F401
        import launch_ros  # noqa: F401
    except ImportError:
        return False
    return True
