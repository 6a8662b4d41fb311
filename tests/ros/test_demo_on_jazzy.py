"""`nutshell demo` typed in a shell where Jazzy is sourced (issue 13's first failure): it runs on
rclpy by default, says so on its first line, ends with ``bag:`` and ``plot:``, and
``ros2 bag play`` of its bag delivers /joint_states to ``ros2 topic echo --once``."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from tests.ros.conftest import REPO, RosSession


@pytest.mark.timeout(300)
def test_demo_on_the_default_backend_and_ros2_bag_play_of_its_bag(
    ros: RosSession, tmp_path: Path
) -> None:
    ros.env.pop("NUTSHELL_BACKEND", None)  # the default a Jazzy user gets
    demo = ros.run(
        sys.executable, "-m", "nutshell", "demo", "--root", str(tmp_path),
        "--domain-id", str(ros.domain_id), timeout=240,
    )  # fmt: skip
    lines = demo.stdout.strip().splitlines()
    assert demo.returncode == 0, demo.stdout + demo.stderr
    assert lines[0].startswith("demo: ROS 2 backend rclpy (default: rclpy imports"), lines[0]
    assert lines[-2].startswith("bag: ") and lines[-1].startswith("plot: "), lines[-3:]
    bag = Path(lines[-2].removeprefix("bag: "))
    if not bag.is_absolute():
        bag = REPO / bag  # relative to the demo's working directory

    echo = ros.start(
        "ros2", "topic", "echo", "--once", "/joint_states", "sensor_msgs/msg/JointState",
        "--no-daemon",
    )  # fmt: skip
    ros.until(lambda: _echo_subscribed(ros), 60, "ros2 topic echo's subscription")
    play = ros.run("ros2", "bag", "play", str(bag), timeout=120)
    assert play.returncode == 0 and "Failed to play" not in play.stderr, play.stderr
    assert echo.proc.wait(30) == 0, echo.output()
    assert "position:" in echo.output(), echo.output()


def _echo_subscribed(ros: RosSession) -> bool:
    out = ros.run("ros2", "topic", "info", "/joint_states", "--no-daemon", timeout=30)
    return "Subscription count: 1" in out.stdout
