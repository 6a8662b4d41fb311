"""A context of the active backend for one task, independent of the default context.

Tools that watch the graph from inside another program (the launch's sim clock, the
experiment's domain probe, the benchmarks' arrival probe) each need a context of their own on a
given domain. ``new_context`` makes one with the active backend's class (rclpy's on the rclpy
backend, ours on the dds backend), so such code never mixes our ``Context`` with rclpy's
``Node``::

    with private_context(domain_id=42) as context:
        node = rt.Node("probe", context=context)
        executor = rt.SingleThreadedExecutor(context=context)
        ...
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator, Sequence
from typing import Any

__all__ = ["new_context", "private_context"]


def new_context(*, domain_id: int | None = None, args: Sequence[str] = ()) -> Any:
    """An initialised context of the active backend on ``domain_id`` (None: ``ROS_DOMAIN_ID``);
    discovery stays on loopback unless the environment widens it (``ros_runtime.discovery``)."""
    import ros_runtime as rt

    context = rt.Context()
    context.init(list(args), domain_id=domain_id)
    return context


@contextlib.contextmanager
def private_context(*, domain_id: int | None = None, args: Sequence[str] = ()) -> Iterator[Any]:
    """`new_context` for the ``with`` block, shut down after it (also after a signal did)."""
    context = new_context(domain_id=domain_id, args=args)
    try:
        yield context
    finally:
        context.try_shutdown()
