"""`nutshell node ...` / `nutshell topic ...` run as separate processes against a peer."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from tests.ros_runtime import conftest as dds_fixtures
from tests.ros_runtime.conftest import REPO, spin_until

# the DDS fixtures of tests/ros_runtime (a fresh context, peer processes)
context = dds_fixtures.context
peer = dds_fixtures.peer


def _cli(*args: str, timeout: float = 30) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "nutshell", *args],
        cwd=REPO,
        env=dict(os.environ),
        capture_output=True,
        text=True,
        timeout=timeout,
    )


@pytest.mark.dds
@pytest.mark.timeout(60)
def test_node_and_topic_listings_see_another_process(peer: Any) -> None:
    p = peer("nodes")
    nodes = _cli("node", "list")
    assert nodes.returncode == 0, nodes.stderr
    assert nodes.stdout.splitlines() == ["/peer_a", "/robot/peer_b"]
    topics = _cli("topic", "list", "-t")
    assert topics.returncode == 0, topics.stderr
    assert "/joint_states [sensor_msgs/msg/JointState]" in topics.stdout.splitlines()
    assert "/robot/status [std_msgs/msg/String]" in topics.stdout.splitlines()
    info = _cli("topic", "info", "-v", "/robot/status")
    assert info.returncode == 0, info.stderr
    gid = p.info["status_writer"]
    dotted = ".".join(gid[i : i + 2] for i in range(0, 32, 2))
    text = info.stdout
    assert text.startswith("Type: std_msgs/msg/String\n\nPublisher count: 1\n")
    for line in (
        "Node name: peer_b",
        "Node namespace: /robot",
        "Endpoint type: PUBLISHER",
        f"GID: {dotted}",
        "  Reliability: RELIABLE",
        "  History (Depth): KEEP_LAST (10)",
        "Topic type hash: RIHS01_df668c740482bbd48fb39d76a70dfd4bd59db1288021743503259e948f6b1a18",
        "Subscription count: 0",
    ):
        assert line in text.splitlines(), (line, text)
    missing = _cli("topic", "info", "/nope", "--spin-time", "0.5")
    assert missing.returncode == 1 and "unknown topic '/nope'" in missing.stderr


@pytest.mark.dds
@pytest.mark.timeout(60)
def test_echo_once_json_and_hz_on_a_best_effort_publisher(peer: Any) -> None:
    peer("best_effort")
    echo = _cli("topic", "echo", "/be", "--once", "--json", "--timeout", "15")
    assert echo.returncode == 0, echo.stderr
    assert [json.loads(line) for line in echo.stdout.splitlines()] == [{"data": "be"}]
    yaml_echo = _cli("topic", "echo", "/be", "--once", "--timeout", "15")
    assert yaml_echo.stdout == "data: be\n---\n"
    hz = _cli("topic", "hz", "/be", "--duration", "2.5")
    assert hz.returncode == 0, hz.stderr
    rates = [float(x) for x in re.findall(r"average rate: ([\d.]+)", hz.stdout)]
    assert rates, hz.stdout
    assert 25.0 < rates[-1] < 75.0  # the peer publishes every 20 ms


@pytest.mark.dds
@pytest.mark.timeout(90)
@pytest.mark.parametrize(("times", "rate"), [(1, 10.0), (3, 20.0), (300, 100.0), (1000, 1000.0)])
def test_pub_times_publishes_exactly_n_and_delivers_every_message(
    context: Any, tmp_path: Path, times: int, rate: float
) -> None:
    """As ``ros2 topic pub --times N``: N messages, no timer call after the last (issue 13:
    ``--times 300 --rate 100`` published 311)."""
    from ros_runtime import msg as m
    from ros_runtime.node import Node
    from ros_runtime.qos import QoSProfile

    node = Node("cli_listener", context=context)
    got: list[Any] = []
    node.create_subscription(m.JointState, "/cli_in", got.append, QoSProfile(depth=2000))
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "nutshell",
            "topic",
            "pub",
            "/cli_in",
            "sensor_msgs/msg/JointState",
            "{name: [j1, j2], position: [0.5, -1]}",
            "--times",
            str(times),
            "--rate",
            str(rate),
            "--qos-depth",
            "2000",
        ],
        cwd=REPO,
        env=dict(os.environ),
        stdout=(tmp_path / "out").open("w"),  # a file: N lines would fill a pipe nobody reads
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        assert spin_until(context, [node], lambda: len(got) >= times, 60), len(got)
        _, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
    assert proc.returncode == 0, err
    out = (tmp_path / "out").read_text()
    announced = re.findall(r"^publishing #(\d+): sensor_msgs\.msg\.JointState\(", out, re.M)
    assert [int(n) for n in announced] == list(range(1, times + 1))
    # the publisher has exited after every sample was acknowledged: a further take finds none
    spin_until(context, [node], lambda: len(got) > times, 0.2)
    assert len(got) == times
    assert [list(g.name) for g in got[:3]] == [["j1", "j2"]] * min(times, 3)
    assert [list(g.position) for g in got[:3]] == [[0.5, -1.0]] * min(times, 3)


def test_pub_rejects_bad_input_before_touching_dds() -> None:
    bad_field = _cli("topic", "pub", "/x", "std_msgs/msg/String", "{text: hi}", "--once")
    assert bad_field.returncode == 1
    assert "has no field 'text' (fields: data)" in bad_field.stderr
    bad_type = _cli("topic", "pub", "/x", "std_msgs/msg/Nope", "{}", "--once")
    assert bad_type.returncode == 1 and "not in the ROS 2 Jazzy typestore" in bad_type.stderr
