"""run_node: a node's console-script body (init, build, spin, destroy, shut down, exit code)."""

from __future__ import annotations

from typing import Any

import pytest

import ros_runtime as rt
from ros_runtime.entry import run_node


class BadParameters(Exception):
    pass


class Recorder:
    """A stand-in node: remembers whether the context was up when built and if destroyed."""

    def __init__(self) -> None:
        self.ok_when_built = rt.ok()
        self.destroyed = 0
        self.spun = 0

    def destroy_node(self) -> None:
        self.destroyed += 1


def test_a_node_runs_until_spin_returns_then_is_destroyed_and_the_context_shut_down(
    ros_domain_id: int,
) -> None:
    built: list[Recorder] = []

    def factory() -> Recorder:
        built.append(Recorder())
        return built[-1]

    def spin(node: Recorder) -> None:
        node.spun += 1

    assert run_node(factory, [], spin=spin) == 0
    (node,) = built
    assert node.ok_when_built and node.spun == 1 and node.destroyed == 1
    assert not rt.ok()


def test_ctrl_c_in_spin_exits_0_and_cleans_up(ros_domain_id: int) -> None:
    node = Recorder()

    def interrupted(_: Any) -> None:
        raise KeyboardInterrupt

    assert run_node(lambda: node, [], spin=interrupted) == 0
    assert node.destroyed == 1 and not rt.ok()


def test_a_startup_error_gives_its_exit_code_and_the_fatal_line_when_asked(
    ros_domain_id: int, capsys: pytest.CaptureFixture[str]
) -> None:
    def refuse() -> Recorder:
        raise BadParameters("rate = -1: must be > 0 [Hz]")

    assert run_node(refuse, [], startup_errors=(BadParameters,)) == 1
    assert not rt.ok()
    assert capsys.readouterr().err == ""  # the node logged it itself
    code = run_node(
        refuse, [], startup_errors=(BadParameters,), startup_exit_code=2, startup_logger="x_node"
    )
    assert code == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert line.startswith("[FATAL]") and line.endswith(
        "[x_node]: cannot start: rate = -1: must be > 0 [Hz]"
    )


def test_other_errors_propagate_after_the_clean_up(ros_domain_id: int) -> None:
    node = Recorder()

    def broken(_: Any) -> None:
        raise RuntimeError("callback failed")

    with pytest.raises(RuntimeError, match="callback failed"):
        run_node(lambda: node, [], startup_errors=(BadParameters,), spin=broken)
    assert node.destroyed == 1 and not rt.ok()
    def crash() -> Recorder:
        raise ZeroDivisionError("a bug, not a refused parameter")

    with pytest.raises(ZeroDivisionError, match="a bug"):
        run_node(crash, [], startup_errors=(BadParameters,))
    assert not rt.ok()


def test_declare_parameter_values_declares_all_dynamically_typed_with_overrides(
    ros_domain_id: int,
) -> None:
    from ros_runtime.context import Context
    from ros_runtime.entry import declare_parameter_values
    from ros_runtime.node import Node

    context = Context()
    context.init(["--ros-args", "-p", "gain:=2", "-p", "robot:=planar2"], domain_id=ros_domain_id)
    try:
        node = Node("settings_node", context=context)
        defaults = {"robot": "arm7", "gain": 1.5, "rate": 100.0, "lockstep": True}
        values = declare_parameter_values(node, defaults)
        assert values == {"robot": "planar2", "gain": 2, "rate": 100.0, "lockstep": True}
        assert list(values) == list(defaults)
        assert all(node.has_parameter(name) for name in defaults)
        # dynamic typing: a declared float may be set to a list afterwards
        node.set_parameters([rt.Parameter("gain", value=[1.0, 2.0])])
        assert node.get_parameter("gain").value == [1.0, 2.0]
        node.destroy_node()
    finally:
        context.shutdown()


class Refused(Exception):
    pass


class _Context:
    def __init__(self) -> None:
        self.shut_down = False

    def ok(self) -> bool:
        return not self.shut_down


class LoggingNode(Recorder):
    def __init__(self) -> None:
        super().__init__()
        self.logger = rt.get_logger("refusing_node")
        self.context = _Context()

    def get_logger(self) -> Any:
        return self.logger


def test_set_up_or_refuse_logs_fatal_destroys_and_raises_the_refusal(
    capsys: pytest.CaptureFixture[str],
) -> None:
    from ros_runtime.entry import set_up_or_refuse

    node = LoggingNode()
    set_up_or_refuse(node, lambda: None, (ValueError,), Refused)
    assert node.destroyed == 0 and capsys.readouterr().err == ""

    def bad() -> None:
        raise ValueError("rate = 0: must be > 0 [Hz]")

    with pytest.raises(Refused, match=r"^rate = 0: must be > 0 \[Hz\]$") as info:
        set_up_or_refuse(node, bad, (ValueError,), Refused)
    assert isinstance(info.value.__cause__, ValueError)
    assert node.destroyed == 1
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert line.startswith("[FATAL]") and line.endswith(
        "[refusing_node]: cannot start: rate = 0: must be > 0 [Hz]"
    )

    def bug() -> None:
        raise KeyError("not a refusal")

    with pytest.raises(KeyError):
        set_up_or_refuse(node, bug, (ValueError,), Refused)
    assert node.destroyed == 1  # other errors pass through untouched


def test_set_up_or_refuse_is_no_refusal_once_a_signal_shut_ros_down(
    capsys: pytest.CaptureFixture[str],
) -> None:
    # rclpy: SIGINT invalidates the context, and the set-up's next call fails on it
    from ros_runtime.entry import set_up_or_refuse

    node = LoggingNode()
    node.context.shut_down = True

    def failing() -> None:
        raise ValueError("publisher's context is invalid")

    with pytest.raises(ValueError, match="context is invalid"):
        set_up_or_refuse(node, failing, (ValueError,), Refused)
    assert "cannot start" not in capsys.readouterr().err
