"""This repository under ``src/`` of a colcon workspace: ``colcon build --symlink-install``,
then ``ros2 pkg executables``, ``ros2 run sim_node sim_node`` and
``ros2 launch nutshell demo.launch.py`` (``make test-ros``; skipped elsewhere).

colcon runs as the user's ROS install has it (its Python is the one the executables start
with); the Python dependencies (pin, numpy, mcap, ...) come from this repository's ``.venv``,
put on PYTHONPATH as a user's ``pip install`` would put them on the path.
"""

from __future__ import annotations

import os
import re
import shutil
import site
import sys
from pathlib import Path

import pytest

from bags.analyze import analyze
from tests.ros.conftest import REPO, RosSession

PACKAGES = [
    "bags", "controller_node", "ik_node", "nutshell", "robot_model", "ros_runtime", "sim_node",
    "trajectory_node",
]  # fmt: skip
EXECUTABLES = [
    "bags bag_recorder", "controller_node controller_node", "ik_node ik_node",
    "nutshell nutshell", "nutshell setpoint_node", "sim_node sim_node",
    "trajectory_node trajectory_node",
]  # fmt: skip


def _dependency_path() -> str:
    """This interpreter's site-packages and the directories its .pth files add (pinocchio's
    cmeel prefix), which PYTHONPATH alone would not process."""
    paths = [p for p in sys.path if p.startswith(sys.prefix) and Path(p).is_dir()]
    return os.pathsep.join(dict.fromkeys(paths + site.getsitepackages()))


@pytest.fixture(scope="module")
def workspace(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A built workspace (module scope: one colcon build for the tests below)."""
    if shutil.which("colcon") is None:
        pytest.skip("colcon is not installed")
    ws = tmp_path_factory.mktemp("colcon_ws")
    (ws / "src").mkdir()
    (ws / "src" / "nutshell").symlink_to(REPO)
    session = RosSession(0)
    listed = session.run("colcon", "list", "--names-only", cwd=ws, timeout=120)
    assert sorted(listed.stdout.split()) == PACKAGES, listed.stdout + listed.stderr
    build = session.run("colcon", "build", "--symlink-install", cwd=ws, timeout=900)
    assert build.returncode == 0, build.stdout[-4000:] + build.stderr[-4000:]
    return ws


def _in_workspace(ros: RosSession, ws: Path) -> None:
    """``source install/setup.bash`` for the session's commands, and the dependencies."""
    sourced = ros.run("bash", "-c", f"source {ws}/install/setup.bash && env -0", cwd=ws)
    assert sourced.returncode == 0, sourced.stderr
    env = dict(item.split("=", 1) for item in sourced.stdout.split("\0") if "=" in item)
    env["PYTHONPATH"] = os.pathsep.join([env.get("PYTHONPATH", ""), _dependency_path()])
    ros.env = {**env, "ROS_DOMAIN_ID": str(ros.domain_id)}


def test_ros2_pkg_executables_and_ros2_run(ros: RosSession, workspace: Path) -> None:
    _in_workspace(ros, workspace)
    listed = ros.run("ros2", "pkg", "executables")
    assert listed.returncode == 0, listed.stderr
    lines = set(listed.stdout.splitlines())
    assert set(EXECUTABLES) <= lines, listed.stdout
    sim = ros.start("ros2", "run", "sim_node", "sim_node", cwd=workspace)
    ros.until(
        lambda: "/sim_node" in ros.run("ros2", "node", "list", "--no-daemon").stdout.split(),
        60,
        "/sim_node of ros2 run in ros2 node list",
    )
    assert sim.stop() == 0, sim.output()


@pytest.mark.timeout(400)
def test_ros2_launch_of_the_shipped_demo_reaches_the_goal(
    ros: RosSession, workspace: Path, tmp_path: Path
) -> None:
    _in_workspace(ros, workspace)
    root = tmp_path / "runs"
    launch = ros.run(
        "ros2", "launch", "nutshell", "demo.launch.py", f"root:={root}", cwd=workspace,
        timeout=300,
    )  # fmt: skip
    assert launch.returncode == 0, launch.stdout[-4000:] + launch.stderr[-4000:]
    bags = [p.parent for p in root.rglob("metadata.yaml")]
    assert len(bags) == 1, (bags, launch.stdout[-2000:])
    task = analyze(bags[0])["task_space"]
    assert task is not None
    assert task["final_position_error_m"] < 1e-3, task
    assert not re.search(r"\[ERROR\].*(sim_node|trajectory_node)", launch.stdout)
