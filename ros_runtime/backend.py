"""Backend selection: ``NUTSHELL_BACKEND=rclpy|dds``; default rclpy when it imports, else dds.

The default is chosen for a ROS 2 user: in a shell where Jazzy is sourced, ``import rclpy``
works and the nodes are real rclpy nodes; elsewhere they run on our CycloneDDS implementation
of the same wire protocol. ``describe_backend()`` says which one is active and why (the first
line of ``nutshell demo``).
"""

from __future__ import annotations

import functools
import importlib.util
import os

from ros_runtime.errors import BackendError

BACKENDS = ("rclpy", "dds")


@functools.cache
def rclpy_import_error() -> str | None:
    """Why ``import rclpy`` fails (None: it works, a sourced ROS 2 install).

    A module that is found but does not import (its C extension built for another Python, a
    half-sourced install) counts as missing, with the reason."""
    try:
        if importlib.util.find_spec("rclpy") is None:
            return "no module named 'rclpy' (ROS 2 is not sourced)"
    except (ImportError, ValueError) as exc:
        return str(exc)
    try:
        import rclpy  # noqa: F401
    except ImportError as exc:
        return f"rclpy is installed but does not import: {exc}"
    return None


def rclpy_available() -> bool:
    """Whether ``import rclpy`` works (a sourced ROS 2 install)."""
    return rclpy_import_error() is None


def _requested(value: str | None) -> str:
    return (os.environ.get("NUTSHELL_BACKEND", "") if value is None else value).strip().lower()


def select_backend(value: str | None = None) -> str:
    """The backend named by ``value`` / ``NUTSHELL_BACKEND``, or the default."""
    text = _requested(value)
    if not text:
        return "rclpy" if rclpy_available() else "dds"
    if text not in BACKENDS:
        raise BackendError(f"NUTSHELL_BACKEND={text!r} is not one of {', '.join(BACKENDS)}")
    if text == "rclpy" and not rclpy_available():
        raise BackendError(
            f"NUTSHELL_BACKEND=rclpy but rclpy cannot be imported ({rclpy_import_error()}); "
            "source ROS 2 Jazzy or use NUTSHELL_BACKEND=dds"
        )
    return text


def describe_backend(value: str | None = None) -> str:
    """``<backend> (<why>)``: the backend `select_backend` picks and the reason."""
    backend = select_backend(value)
    if _requested(value):
        return f"{backend} (NUTSHELL_BACKEND={backend})"
    if backend == "rclpy":
        return "rclpy (default: rclpy imports, ROS 2 is sourced; NUTSHELL_BACKEND=dds for ours)"
    return (
        f"dds (default: {rclpy_import_error()}; our CycloneDDS implementation of ROS 2 "
        "Jazzy's wire protocol)"
    )


BACKEND = select_backend()
