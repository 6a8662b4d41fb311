"""Backend selection, and the rclpy backend where rclpy exists."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from ros_runtime import backend
from ros_runtime.errors import BackendError

HAS_RCLPY = backend.rclpy_available()


def test_explicit_dds_and_bad_names() -> None:
    assert backend.select_backend("dds") == "dds"
    assert backend.select_backend("DDS ") == "dds"
    with pytest.raises(BackendError, match="'zenoh' is not one of rclpy, dds"):
        backend.select_backend("zenoh")


def test_default_follows_rclpy_availability(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("NUTSHELL_BACKEND", raising=False)
    assert backend.select_backend() == ("rclpy" if HAS_RCLPY else "dds")
    monkeypatch.setenv("NUTSHELL_BACKEND", "dds")
    assert backend.select_backend() == "dds"


@pytest.mark.skipif(HAS_RCLPY, reason="rclpy is importable here")
def test_rclpy_requested_but_missing_is_an_error() -> None:
    with pytest.raises(BackendError, match=r"rclpy cannot be imported \(no module named 'rclpy'"):
        backend.select_backend("rclpy")


def test_describe_backend_says_which_and_why(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("NUTSHELL_BACKEND", raising=False)
    default = backend.describe_backend()
    if HAS_RCLPY:
        assert default.startswith("rclpy (default: rclpy imports, ROS 2 is sourced")
    else:
        assert default.startswith("dds (default: no module named 'rclpy' (ROS 2 is not sourced)")
    assert backend.describe_backend("dds") == "dds (NUTSHELL_BACKEND=dds)"


def test_a_found_rclpy_that_does_not_import_counts_as_missing(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    # e.g. a Jazzy install built for another Python on PYTHONPATH
    (tmp_path / "rclpy").mkdir()
    (tmp_path / "rclpy" / "__init__.py").write_text("raise ImportError('_rclpy_pybind11 ABI')\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.delitem(sys.modules, "rclpy", raising=False)
    backend.rclpy_import_error.cache_clear()
    try:
        assert backend.rclpy_import_error() == (
            "rclpy is installed but does not import: _rclpy_pybind11 ABI"
        )
        assert backend.select_backend("") == "dds"
    finally:
        backend.rclpy_import_error.cache_clear()


@pytest.mark.skipif(not HAS_RCLPY, reason="rclpy is not installed (no ROS 2 Jazzy here)")
def test_rclpy_backend_converts_our_qos() -> None:  # pragma: no cover - needs ROS 2
    import rclpy.qos

    from ros_runtime.qos import latched_qos
    from ros_runtime.rclpy_backend import to_rclpy_qos

    converted = to_rclpy_qos(latched_qos)
    assert converted.durability == rclpy.qos.DurabilityPolicy.TRANSIENT_LOCAL
    assert converted.depth == 1


@pytest.mark.skipif(not HAS_RCLPY, reason="rclpy is not installed (no ROS 2 Jazzy here)")
def test_rclpy_backend_messages_are_rclpys(
    monkeypatch: pytest.MonkeyPatch,
) -> None:  # pragma: no cover
    import sensor_msgs.msg  # type: ignore[import-not-found]

    monkeypatch.setattr(backend, "BACKEND", "rclpy")
    from ros_runtime import msg

    monkeypatch.setattr(msg, "BACKEND", "rclpy")
    assert msg.get("sensor_msgs/msg/JointState") is sensor_msgs.msg.JointState
