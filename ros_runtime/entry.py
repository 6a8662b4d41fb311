"""The body of a node's console script: init, build the node, spin, clean up, exit code.

Every node's ``main(args=None)`` in the demo_nodes_py layout does the same::

    rclpy.init(args=args)
    node = MyNode()
    try:
        rclpy.spin(node)
    except KeyboardInterrupt:
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()

``run_node(MyNode, args)`` is that, with the start-up failure handled: a node whose parameters
are refused raises one of ``startup_errors`` from its constructor (after logging the reason, or
``run_node`` logs ``cannot start: <reason>`` as FATAL under ``startup_logger``), and the process
exits ``startup_exit_code`` instead of showing a traceback. Works on both backends (it only uses
``init``, ``spin``, ``destroy_node`` and ``try_shutdown`` of ``ros_runtime``).

``set_up_or_refuse(node, node._setup, (MyError, ValueError), MyConfigError)`` is the constructor
side of that: the set-up either works, or logs ``cannot start: <reason>`` as FATAL, destroys the
node and raises the node's configuration error (which ``run_node`` turns into the exit code).

``declare_parameter_values(node, DEFAULTS)`` declares a node's whole settings table (dynamically
typed, so ``-p gain:=2`` or a list may replace a float) and returns the values in force, which
the node's pure settings module then validates.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Mapping, Sequence
from typing import Any, TypeVar

__all__ = ["declare_parameter_values", "run_node", "set_up_or_refuse", "startup_phase"]

N = TypeVar("N")


def run_node(
    node_factory: Callable[[], N],
    args: Sequence[str] | None = None,
    *,
    startup_errors: tuple[type[BaseException], ...] = (),
    startup_exit_code: int = 1,
    startup_logger: str | None = None,
    spin: Callable[[N], None] | None = None,
) -> int:
    """Run one node until SIGINT/SIGTERM (or until ``spin`` returns); the exit code.

    ``node_factory`` builds the node after ``init(args)`` (``args``: the command line, None for
    ``sys.argv``). An exception of ``startup_errors`` raised by it gives ``startup_exit_code``
    (logged as ``cannot start: <reason>`` under ``startup_logger`` when that is given; otherwise
    the node has logged it). ``spin(node)`` replaces ``ros_runtime.spin(node)``. Ctrl-C exits 0;
    the node is destroyed and the context shut down in every case.
    """
    import ros_runtime as rt

    rt.init(args=list(args) if args is not None else None)
    node: Any = None
    try:
        try:
            with startup_phase():
                node = node_factory()
        except startup_errors as exc:
            if not rt.ok():
                return 0  # stopped by a signal while it was being built
            if startup_logger is not None:
                rt.get_logger(startup_logger).fatal(f"cannot start: {exc}")
            return startup_exit_code
        except Exception:
            if rt.ok():
                raise
            return 0  # rclpy: a signal shut the context down mid-build, every later call fails
        (spin or rt.spin)(node)
    except KeyboardInterrupt:
        pass
    finally:
        if node is not None:
            node.destroy_node()
        rt.try_shutdown()
    return 0


def startup_phase() -> contextlib.AbstractContextManager[Any]:
    """``with startup_phase(): node = MyNode()``: while a node is built, SIGINT/SIGTERM only
    request the shutdown (``spin`` then returns at once), as for an rclpy node started with
    SIGINT ignored. A KeyboardInterrupt raised there could surface inside an ``exec``
    (dataclass creation at import time), after which CPython 3.11 ends the process by SIGINT
    (exit 130) although ``run_node`` caught it."""
    import ros_runtime as rt

    if rt.BACKEND != "dds":
        return contextlib.nullcontext()
    from ros_runtime import signals

    return signals.spinning()


def declare_parameter_values(node: Any, defaults: Mapping[str, Any]) -> dict[str, Any]:
    """Declare each ``name: default`` of ``defaults`` on ``node`` with a dynamically typed
    descriptor (rclpy's ``ParameterDescriptor(dynamic_typing=True)``); the values in force
    (overrides from ``--ros-args -p`` / ``--params-file`` win), in the order of ``defaults``."""
    import ros_runtime as rt

    values: dict[str, Any] = {}
    for name, default in defaults.items():
        descriptor = rt.ParameterDescriptor(dynamic_typing=True)
        values[name] = node.declare_parameter(name, default, descriptor).value
    return values


def set_up_or_refuse(
    node: Any,
    setup: Callable[[], None],
    errors: tuple[type[BaseException], ...],
    refusal: Callable[[str], BaseException],
) -> None:
    """Run ``setup()``; on one of ``errors``: log ``cannot start: <reason>`` as FATAL on the
    node's logger, destroy the node and raise ``refusal(<reason>)`` chained to the error."""
    try:
        setup()
    except errors as exc:
        if not node.context.ok():
            raise  # a signal shut ROS down during the set-up (rclpy): not a refusal
        node.get_logger().fatal(f"cannot start: {exc}")
        node.destroy_node()
        raise refusal(str(exc)) from exc
