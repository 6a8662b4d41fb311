"""The real ROS 2 Jazzy tools against our nodes and bags (``make test-ros``; skipped elsewhere).

- ros2cli (``ros2 node list/info``, ``ros2 topic echo/info -v``) sees a dds-backend node as an
  rclpy node;
- ``ros2 bag play`` of a bag our recorder wrote delivers every message to an rclpy subscriber,
  and ``ros2 bag info`` agrees with ``nutshell bag info``;
- a bag ``ros2 bag record`` wrote is read, summarised and analysed by ``nutshell bag``;
- our recorder runs on rclpy (raw subscriptions) and records the nodes of the other backend.
"""

from __future__ import annotations

import re
import signal
import sys
from pathlib import Path

from bags.info import bag_info
from ros_runtime.type_hash import type_hash
from tests.ros.conftest import Process, RosSession

FREE_RUNNING_SIM = ("-p", "lockstep:=false", "-p", "publish_every:=10")  # /joint_states 100 Hz


def _node_listed(ros: RosSession, name: str) -> bool:
    out = ros.run("ros2", "node", "list", "--no-daemon", timeout=30)
    return name in out.stdout.split()


def _subscribed(ros: RosSession, topic: str, count: int = 1) -> bool:
    out = ros.run("ros2", "topic", "info", topic, "--no-daemon", timeout=30)
    found = re.search(r"Subscription count: (\d+)", out.stdout)
    return found is not None and int(found.group(1)) >= count


def test_ros2cli_sees_a_dds_backend_node_as_an_rclpy_node(ros: RosSession) -> None:
    ros.node("sim_node.node", *FREE_RUNNING_SIM, backend="dds")
    ros.until(lambda: _node_listed(ros, "/sim_node"), 60, "/sim_node in ros2 node list")
    info = ros.run("ros2", "node", "info", "/sim_node", "--no-daemon")
    assert info.returncode == 0, info.stderr
    assert "/joint_states: sensor_msgs/msg/JointState" in info.stdout
    assert "/effort_command: sensor_msgs/msg/JointState" in info.stdout
    echo = ros.run("ros2", "topic", "echo", "--once", "/joint_states", "--no-daemon")
    assert echo.returncode == 0, echo.stderr
    assert re.search(r"^position:\n- ", echo.stdout, re.M), echo.stdout
    verbose = ros.run("ros2", "topic", "info", "-v", "/joint_states", "--no-daemon")
    assert verbose.returncode == 0, verbose.stderr
    expected_hash = type_hash("sensor_msgs/msg/JointState")
    assert f"Topic type hash: {expected_hash}" in verbose.stdout
    assert "Node name: sim_node" in verbose.stdout
    assert "Reliability: RELIABLE" in verbose.stdout


def _counted(counter: Process) -> int:
    counts = re.findall(r"^count (\d+)$", counter.output(), re.M)
    return int(counts[-1]) if counts else 0


def _record_for(ros: RosSession, recorder: Process, samples: int) -> None:
    """Let ``recorder`` (subscribed to /joint_states) run while ``samples`` more /joint_states
    arrive at an rclpy subscriber started beside it, then stop it with SIGINT (exit 0)."""
    counter = ros.start(sys.executable, "-m", "tests.ros.count_messages", "/joint_states")
    ros.until(lambda: _subscribed(ros, "/joint_states", 2), 60, "both subscriptions")
    base = _counted(counter)
    assert counter.wait_for(lambda _out: _counted(counter) >= base + samples, 60), counter.output()
    assert recorder.stop(signal.SIGINT) == 0, recorder.output()
    counter.stop(signal.SIGINT)


def _record_with_our_recorder(ros: RosSession, bag: Path, backend: str) -> None:
    """Our recorder on ``backend`` records a free-running dds sim_node for a while; the
    sim_node is stopped after (a later play must be the only publisher)."""
    sim = ros.node("sim_node.node", *FREE_RUNNING_SIM, backend="dds")
    recorder = ros.start(
        sys.executable, "-m", "bags.recorder", "-o", str(bag), "/joint_states", "/clock",
        "/robot_description", backend=backend,
    )  # fmt: skip
    _record_for(ros, recorder, 300)
    assert sim.stop(signal.SIGINT) == 0, sim.output()


def _play_into_subscriber(ros: RosSession, bag: Path, topic: str) -> tuple[int, str]:
    """``ros2 bag play`` (started paused) into an rclpy subscriber; (messages it got, output)."""
    counter = ros.start(sys.executable, "-m", "tests.ros.count_messages", topic)
    assert counter.wait_for(lambda out: "ready" in out, 60), counter.output()
    player = ros.start("ros2", "bag", "play", str(bag), "--start-paused")
    assert counter.wait_for(lambda out: "matched" in out, 60), player.output()
    resume = ros.run(
        "ros2", "service", "call", "/rosbag2_player/resume", "rosbag2_interfaces/srv/Resume"
    )
    assert resume.returncode == 0, resume.stderr
    assert player.proc.wait(120) == 0, player.output()
    counter.stop(signal.SIGINT)
    return _counted(counter), player.output()


def test_ros2_bag_play_delivers_every_message_of_our_recorders_bag(
    ros: RosSession, tmp_path: Path
) -> None:
    bag = tmp_path / "ours"
    _record_with_our_recorder(ros, bag, backend="dds")
    ours = bag_info(bag)
    recorded = {t.name: t.count for t in ours.topics}
    info = ros.run("ros2", "bag", "info", str(bag))
    assert info.returncode == 0, info.stderr
    assert re.search(r"Storage id:\s+mcap", info.stdout), info.stdout
    assert re.search(rf"Messages:\s+{ours.message_count}\b", info.stdout), info.stdout
    line = re.search(r"Topic: /joint_states \| Type: sensor_msgs/msg/JointState \| "
                     r"Count: (\d+)", info.stdout)  # fmt: skip
    assert line is not None and int(line.group(1)) == recorded["/joint_states"], info.stdout
    got, output = _play_into_subscriber(ros, bag, "/joint_states")
    assert "Failed to play" not in output, output
    assert got == recorded["/joint_states"], output


def test_our_recorder_on_rclpy_records_a_dds_graph_and_the_bag_plays(
    ros: RosSession, tmp_path: Path
) -> None:
    bag = tmp_path / "on_rclpy"
    _record_with_our_recorder(ros, bag, backend="rclpy")
    recorded = {t.name: t.count for t in bag_info(bag).topics}
    assert recorded["/joint_states"] >= 300 and recorded["/clock"] > 0, recorded
    assert recorded.get("/robot_description") == 1, recorded  # latched, published before
    got, output = _play_into_subscriber(ros, bag, "/joint_states")
    assert got == recorded["/joint_states"], output


def test_a_ros2_bag_record_bag_is_read_and_analysed_by_nutshell(
    ros: RosSession, tmp_path: Path
) -> None:
    bag = tmp_path / "theirs"
    ros.node("sim_node.node", *FREE_RUNNING_SIM, backend="dds")
    recorder: Process = ros.start(
        "ros2", "bag", "record", "-s", "mcap", "-o", str(bag), "/joint_states", "/clock"
    )
    _record_for(ros, recorder, 200)
    theirs = ros.run("ros2", "bag", "info", str(bag))
    total = re.search(r"Messages:\s+(\d+)", theirs.stdout)
    assert total is not None, theirs.stdout
    info = ros.run(sys.executable, "-m", "nutshell", "bag", "info", str(bag))
    assert info.returncode == 0, info.stderr
    assert bag_info(bag).message_count == int(total.group(1))
    analysed = ros.run(sys.executable, "-m", "nutshell", "bag", "analyze", str(bag))
    assert analysed.returncode == 0, analysed.stderr
    assert "/joint_states" in analysed.stdout or "joint" in analysed.stdout, analysed.stdout
