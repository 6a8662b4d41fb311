"""Checks with a real ROS 2 Jazzy (``make test-ros``): its tools against our nodes and bags.

Every test here needs a sourced Jazzy (``ros2`` on PATH, ``import rclpy`` working) and runs
only when ``NUTSHELL_TEST_ROS=1`` (set by ``make test-ros``); ``make test`` skips them with that
reason. DDS stays on loopback: ``make test-ros`` exports the loopback ``CYCLONEDDS_URI``; if
it is missing, this module sets the one ``ros_runtime.discovery`` builds for LOCALHOST, so the
real tools (rmw_cyclonedds_cpp) and our nodes discover over 127.0.0.1 only.

The ``ros2`` commands run with ``--no-daemon`` where they have it; any daemon a command starts
anyway is stopped when its test ends (``ros2 daemon stop`` on that test's domain).
"""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path

import pytest

from ros_runtime import discovery

REPO = Path(__file__).resolve().parents[2]
ENABLED = os.environ.get("NUTSHELL_TEST_ROS") == "1"
REASON = "needs a sourced ROS 2 Jazzy: ROS_SETUP=/opt/ros/jazzy/setup.bash make test-ros"

if ENABLED and not os.environ.get("CYCLONEDDS_URI"):
    os.environ["CYCLONEDDS_URI"] = discovery.cyclonedds_config("LOCALHOST") or ""


def ros_ready() -> str | None:
    """Why the real-Jazzy checks cannot run here (None: they can)."""
    if not ENABLED:
        return REASON
    if shutil.which("ros2") is None:
        return "ros2 is not on PATH: source ROS 2 Jazzy (ROS_SETUP=...)"
    from ros_runtime.backend import rclpy_import_error

    return rclpy_import_error()


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    reason = ros_ready()
    if reason is None:
        return
    for item in items:
        if Path(str(item.fspath)).is_relative_to(Path(__file__).parent):
            item.add_marker(pytest.mark.skip(reason=reason))


class Process:
    """A child process (its own session) whose merged output a thread collects."""

    def __init__(self, args: Sequence[str], env: dict[str, str], cwd: Path = REPO) -> None:
        self.args = list(args)
        self.proc = subprocess.Popen(
            self.args,
            cwd=cwd,
            env=env,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
            start_new_session=True,
        )
        self.lines: list[str] = []
        self._cond = threading.Condition()
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self) -> None:
        assert self.proc.stdout is not None
        for line in self.proc.stdout:
            with self._cond:
                self.lines.append(line.rstrip("\n"))
                self._cond.notify_all()

    def output(self) -> str:
        with self._cond:
            return "\n".join(self.lines)

    def wait_for(self, predicate: Callable[[str], bool], timeout: float) -> bool:
        """Wait until ``predicate(output so far)`` holds (False after ``timeout`` [s])."""
        deadline = time.monotonic() + timeout
        with self._cond:
            while not predicate("\n".join(self.lines)):
                remaining = deadline - time.monotonic()
                if remaining <= 0 or self.proc.poll() is not None:
                    return predicate("\n".join(self.lines))
                self._cond.wait(min(remaining, 0.5))
        return True

    def stop(self, sig: int = signal.SIGINT, timeout: float = 15.0) -> int:
        """Send ``sig`` to its process group and wait; SIGKILL after ``timeout`` [s]."""
        if self.proc.poll() is None:
            os.killpg(self.proc.pid, sig)
        try:
            return self.proc.wait(timeout)
        except subprocess.TimeoutExpired:
            os.killpg(self.proc.pid, signal.SIGKILL)
            self.proc.wait(5)
            raise AssertionError(f"{self.args} ignored {sig} for {timeout} s") from None

    def kill(self) -> None:
        if self.proc.poll() is None:
            os.killpg(self.proc.pid, signal.SIGKILL)
            self.proc.wait(5)


class RosSession:
    """The environment of one test (its domain, loopback) and the processes it started."""

    def __init__(self, domain_id: int) -> None:
        self.domain_id = domain_id
        self.env = dict(os.environ, ROS_DOMAIN_ID=str(domain_id), PYTHONUNBUFFERED="1")
        self.env.setdefault("RMW_IMPLEMENTATION", "rmw_cyclonedds_cpp")
        self.env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
        self.started: list[Process] = []

    def start(self, *args: str, backend: str | None = None, cwd: Path = REPO) -> Process:
        """Start ``args`` (``NUTSHELL_BACKEND=backend`` when given)."""
        env = dict(self.env)
        if backend is not None:
            env["NUTSHELL_BACKEND"] = backend
        process = Process(args, env, cwd)
        self.started.append(process)
        return process

    def node(self, module: str, *ros_args: str, backend: str = "dds") -> Process:
        """``python -m <module> --ros-args ...`` on ``backend``."""
        return self.start(sys.executable, "-m", module, "--ros-args", *ros_args, backend=backend)

    def run(
        self, *args: str, timeout: float = 60.0, backend: str | None = None, cwd: Path = REPO
    ) -> subprocess.CompletedProcess[str]:
        """Run ``args`` to completion (stdout and stderr apart)."""
        env = dict(self.env)
        if backend is not None:
            env["NUTSHELL_BACKEND"] = backend
        return subprocess.run(
            list(args), cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout
        )

    def until(
        self, check: Callable[[], bool], timeout: float, what: str, every: float = 0.5
    ) -> None:
        """Repeat ``check()`` (typically a ``ros2`` query) until it holds; fail after
        ``timeout`` [s] naming ``what``. ``every`` [s] paces the queries (each one starts a
        ROS 2 process; the condition, not the pause, ends the wait)."""
        deadline = time.monotonic() + timeout
        while not check():
            if time.monotonic() > deadline:
                raise AssertionError(f"timed out after {timeout} s waiting for {what}")
            time.sleep(every)

    def close(self) -> None:
        for process in self.started:
            process.kill()
        subprocess.run(
            ["ros2", "daemon", "stop"],
            env=self.env,
            capture_output=True,
            timeout=30,
            check=False,
        )


@pytest.fixture
def ros(ros_domain_id: int) -> Iterator[RosSession]:
    """A `RosSession` on this test's leased domain; everything it started is ended after."""
    session = RosSession(ros_domain_id)
    try:
        yield session
    finally:
        session.close()
