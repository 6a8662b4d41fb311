"""``node & ...; kill -INT $!`` from a non-interactive shell script stops every node (issue 13).

A non-interactive shell starts background jobs with SIGINT ignored; rclpy installs its handler
whatever the inherited disposition, and so must we: every node and the recorder, started from a
``bash`` script with ``&``, leaves the graph and exits 0 within 2 s of SIGINT.
"""

from __future__ import annotations

import os
import selectors
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import pytest

from tests.ros_runtime.conftest import REPO, spin_until

# (module, node name, its own arguments before --ros-args)
NODES = [
    ("sim_node.node", "sim_node", []),
    ("trajectory_node.node", "trajectory_node", []),
    ("controller_node.node", "controller_node", []),
    ("ik_node.node", "ik_node", []),
    ("bags.recorder", "bag_recorder", ["--all", "-o", "{tmp}/bag"]),
]
# bash starts "$@" & with SIGINT ignored (no job control in a script)
_SCRIPT = """
"$@" &
pid=$!
echo "pid $pid"
wait "$pid"
echo "rc $?"
"""


def _read_line(proc: subprocess.Popen[str], prefix: str, timeout: float) -> str:
    """The rest of the script's first output line starting with ``prefix`` (AssertionError
    after ``timeout`` [s])."""
    assert proc.stdout is not None
    deadline = time.monotonic() + timeout
    with selectors.DefaultSelector() as selector:
        selector.register(proc.stdout, selectors.EVENT_READ)
        while (remaining := deadline - time.monotonic()) > 0:
            if not selector.select(remaining):
                continue
            line = proc.stdout.readline()
            if not line:
                break
            if line.startswith(prefix):
                return line[len(prefix) :].strip()
    raise AssertionError(f"the script printed no {prefix!r} line within {timeout} s")


def _ignored_sigint_in_background_job() -> bool:
    probe = "import signal; print(signal.getsignal(signal.SIGINT) is signal.SIG_IGN)"
    out = subprocess.run(
        ["bash", "-c", f'"{sys.executable}" -c "{probe}" & wait'],
        capture_output=True,
        text=True,
        timeout=30,
    )
    return out.stdout.strip() == "True"


def test_a_script_starts_background_jobs_with_sigint_ignored() -> None:
    # the premise of the tests below: without our handler the node would never see SIGINT
    assert _ignored_sigint_in_background_job()


@pytest.mark.dds
@pytest.mark.timeout(90)
@pytest.mark.parametrize(("module", "name", "own_args"), NODES, ids=[n[1] for n in NODES])
def test_sigint_stops_a_node_started_with_ampersand_from_a_script(
    context: Any, tmp_path: Path, module: str, name: str, own_args: list[str]
) -> None:
    from ros_runtime.node import Node

    args = [a.format(tmp=tmp_path) for a in own_args]
    proc = subprocess.Popen(
        ["bash", "-c", _SCRIPT, "script", sys.executable, "-m", module, *args],
        cwd=REPO,
        env=dict(os.environ, PYTHONUNBUFFERED="1"),
        stdout=subprocess.PIPE,
        stderr=(tmp_path / "stderr").open("w"),
        text=True,
        start_new_session=True,  # its own process group: a leftover is killed with it
    )
    try:
        pid = int(_read_line(proc, "pid ", 30))
        watcher = Node("script_watcher", context=context)

        def in_graph() -> bool:
            return name in watcher.get_node_names()

        assert spin_until(context, [watcher], in_graph, 45), f"{name} never joined the graph"
        os.kill(pid, signal.SIGINT)
        start = time.monotonic()
        code = int(_read_line(proc, "rc ", 10))
        elapsed = time.monotonic() - start
        err = (tmp_path / "stderr").read_text()
        assert code == 0, err
        assert elapsed < 2.0, f"{name} took {elapsed:.2f} s to stop\n{err}"
        assert spin_until(context, [watcher], lambda: not in_graph(), 5)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
        proc.wait(10)
