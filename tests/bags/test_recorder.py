"""The live recorder on a local DDS: bytes as published, SIGINT/SIGTERM finish, SIGKILL + recover.

Each test runs the recorder as a subprocess (``python -m bags.recorder``) on its own
ROS_DOMAIN_ID (loopback) and publishes from this process through ros_runtime. Payloads come
from rosbags' serialize_cdr; their lengths are multiples of 4, so the wire adds no padding and
what the bag holds must be the published bytes exactly.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from mcap.reader import make_reader
from rosbags.highlevel import AnyReader

from bags.reader import BagReader
from bags.recover import recover
from tests.bags.synthetic import TS, desired_state, joint_state, string_msg

pytestmark = [pytest.mark.dds, pytest.mark.timeout(120)]
REPO = Path(__file__).resolve().parents[2]


def _pythonpath() -> str:
    """The repository first, then the caller's path (a sourced ROS 2 puts rclpy there)."""
    return os.pathsep.join(p for p in (str(REPO), os.environ.get("PYTHONPATH", "")) if p)


def _start(bag: Path, *args: str) -> subprocess.Popen[str]:
    env = dict(os.environ, PYTHONPATH=_pythonpath())
    return subprocess.Popen(
        [sys.executable, "-m", "bags.recorder", "-o", str(bag), *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
    )


def _stop(proc: subprocess.Popen[str], sig: int) -> tuple[str, str]:
    proc.send_signal(sig)
    out, err = proc.communicate(timeout=30)
    return out, err


@pytest.fixture
def rt_node(ros_domain_id: int) -> Iterator[Any]:
    import ros_runtime as rt

    rt.init([])
    node = rt.Node("bag_test_publisher")
    try:
        yield node
    finally:
        node.destroy_node()
        rt.shutdown()


def _wait_matched(pub: Any, timeout: float = 20.0) -> None:
    start = time.monotonic()
    while pub.get_subscription_count() == 0:
        assert time.monotonic() - start < timeout, "the recorder never subscribed"
        time.sleep(0.02)
    time.sleep(0.2)


def _js_payloads(n: int) -> list[bytes]:
    names = [f"joint{i}" for i in range(1, 8)]
    out = [
        joint_state(i * 1_000_000, names, np.arange(7) + i, -np.arange(7.0), [i] * 7)
        for i in range(n)
    ]
    assert all(len(p) % 4 == 0 for p in out)
    return out


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_recorded_bytes_are_the_published_bytes(tmp_path: Path, rt_node: Any, sig: int) -> None:
    from ros_runtime.msg import JointState, JointTrajectory, String
    from ros_runtime.qos import QoSProfile, latched_qos

    node: Any = rt_node
    urdf = string_msg("<robot name='rr0'/>")
    assert len(urdf) % 4 == 0
    before = time.time_ns()
    latched = node.create_publisher(String, "/robot_description", latched_qos)
    latched.publish(urdf)  # before the recorder exists: recorded thanks to transient local
    bag = tmp_path / "rec"
    proc = _start(bag, "/joint_states", "/desired_state", "/robot_description")
    js = node.create_publisher(JointState, "/joint_states", QoSProfile(depth=1000))
    ds = node.create_publisher(JointTrajectory, "/desired_state", QoSProfile(depth=1000))
    _wait_matched(js)
    _wait_matched(ds)
    sent_js = _js_payloads(300)
    sent_ds = [desired_state(i, ["joint1", "joint2"], [i, 0.5]) for i in range(300)]
    for a, b in zip(sent_js, sent_ds, strict=True):
        js.publish(a)
        ds.publish(b)
    js.wait_for_all_acked(10)
    ds.wait_for_all_acked(10)
    time.sleep(0.3)
    out, err = _stop(proc, sig)
    assert proc.returncode == 0, err
    assert "wrote" in out and "Traceback" not in err

    expected = {"/joint_states": sent_js, "/desired_state": sent_ds, "/robot_description": [urdf]}
    for target in (bag, bag / "rec_0.mcap"):
        with AnyReader([target]) as reader:
            got: dict[str, list[bytes]] = {}
            for conn, _t, raw in reader.messages():
                got.setdefault(conn.topic, []).append(bytes(raw))
        assert got == expected
    with open(bag / "rec_0.mcap", "rb") as f:
        msgs = list(make_reader(f, validate_crcs=True).iter_messages(log_time_order=False))
    for _, ch, m in msgs:
        assert before <= m.publish_time <= m.log_time < time.time_ns()
        assert ch.metadata["topic_type_hash"].startswith("RIHS01_")
    qos = {ch.topic: yaml.safe_load(ch.metadata["offered_qos_profiles"]) for _, ch, _ in msgs}
    assert qos["/robot_description"][0]["durability"] == "transient_local"
    assert qos["/joint_states"][0]["depth"] == 1000  # the publisher's offered profile
    meta = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert meta["message_count"] == 601
    with open(bag / "rec_0.mcap", "rb") as f:  # the MCAP record holds the bare document
        records = [m for m in make_reader(f).iter_metadata() if m.name == "rosbag2"]
    assert yaml.safe_load(records[-1].metadata["serialized_metadata"]) == meta


def test_all_topics_including_later_ones_and_exclude(tmp_path: Path, rt_node: Any) -> None:
    from ros_runtime.msg import JointState

    node: Any = rt_node
    first = node.create_publisher(JointState, "/first", 10)
    skipped = node.create_publisher(JointState, "/debug/noise", 10)
    bag = tmp_path / "all"
    proc = _start(bag, "--all", "--exclude", "^/debug")
    _wait_matched(first)
    later = node.create_publisher(JointState, "/later", 10)
    _wait_matched(later)
    payload = _js_payloads(1)[0]
    for pub in (first, skipped, later):
        pub.publish(payload)
        pub.wait_for_all_acked(5)
    time.sleep(0.3)
    _stop(proc, signal.SIGINT)
    assert proc.returncode == 0
    with BagReader(bag) as r:
        # an rclpy recorder logs to /rosout itself, and records it as ros2 bag record -a does
        recorded = {m.topic for m in r.messages()} - {"/rosout"}
        assert recorded == {"/first", "/later"}
        assert "/debug/noise" not in r.topics


def test_sigkill_mid_recording_then_recover(tmp_path: Path, rt_node: Any) -> None:
    from ros_runtime.msg import JointState
    from ros_runtime.qos import QoSProfile

    node: Any = rt_node
    bag = tmp_path / "killed"
    proc = _start(bag, "/joint_states", "--max-chunk-duration", "0.25")
    pub = node.create_publisher(JointState, "/joint_states", QoSProfile(depth=1000))
    _wait_matched(pub)
    sent = _js_payloads(3000)
    rate = 2000.0  # [msgs/s]
    start = time.perf_counter()
    for i, data in enumerate(sent):
        if i == 2000:
            proc.send_signal(signal.SIGKILL)  # while messages keep flowing
        pub.publish(data)
        while time.perf_counter() < start + (i + 1) / rate:
            pass
    proc.wait(timeout=10)
    assert not (bag / "metadata.yaml").exists()
    result = recover(bag)
    with BagReader(bag) as r:
        got = [m.data for m in r.messages()]
    assert got == sent[: len(got)]  # every saved message, in order, byte for byte
    assert result.messages_saved == len(got)
    # lost: at most the open chunk (0.25 s of data, plus the poll period and delivery slack)
    assert 2000 - len(got) <= rate * (0.25 + 0.1) + 200


def test_nutshell_bag_record_on_sim_time(tmp_path: Path, rt_node: Any) -> None:
    from ros_runtime.msg import Clock, JointState
    from ros_runtime.qos import QoSProfile

    def clock(ns: int) -> bytes:
        t = TS.types["builtin_interfaces/msg/Time"](sec=ns // 10**9, nanosec=ns % 10**9)
        return bytes(
            TS.serialize_cdr(
                TS.types["rosgraph_msgs/msg/Clock"](clock=t), "rosgraph_msgs/msg/Clock"
            )
        )

    node: Any = rt_node
    bag = tmp_path / "sim"
    env = dict(os.environ, PYTHONPATH=_pythonpath())
    proc = subprocess.Popen(
        [sys.executable, "-m", "nutshell", "bag", "record", "-o", str(bag), "/joint_states",
         "--use-sim-time", "--duration", "4"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env,
    )  # fmt: skip
    js = node.create_publisher(JointState, "/joint_states", QoSProfile(depth=100))
    ck = node.create_publisher(Clock, "/clock", 10)
    _wait_matched(js)
    _wait_matched(ck)
    sent = _js_payloads(6)
    for data in sent[:5]:  # before any /clock: must not be stamped 0
        js.publish(data)
    js.wait_for_all_acked(5)
    ck.publish(clock(7_000_000_000))
    ck.wait_for_all_acked(5)
    time.sleep(0.2)
    js.publish(sent[5])
    js.wait_for_all_acked(5)
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 0, err
    with BagReader(bag) as r:
        got = [(m.topic, m.data, m.log_time_ns) for m in r.messages()]
    assert sorted(d for t, d, _ in got if t == "/joint_states") == sorted(sent)
    assert {log for _, _, log in got} == {7_000_000_000}
    assert "/clock" in {t for t, _, _ in got}


def test_recorder_on_a_sim_time_node_subscribes_before_the_first_clock(
    tmp_path: Path, rt_node: Any
) -> None:
    # a node with use_sim_time:=true has a stopped clock until /clock arrives; the recorder
    # must still discover and subscribe (in lockstep nothing publishes /clock before that)
    from ros_runtime.msg import JointState
    from ros_runtime.qos import QoSProfile

    node: Any = rt_node
    bag = tmp_path / "simnode"
    proc = _start(
        bag, "/joint_states", "--use-sim-time", "--ros-args", "-p", "use_sim_time:=true"
    )
    try:
        js = node.create_publisher(JointState, "/joint_states", QoSProfile(depth=100))
        _wait_matched(js)
        sent = _js_payloads(3)
        for data in sent:
            js.publish(data)
        js.wait_for_all_acked(5)
        _, err = _stop(proc, signal.SIGINT)
        assert proc.returncode == 0, err
    finally:
        proc.kill()
        proc.wait(timeout=30)
    with BagReader(bag) as r:
        got = sorted(m.data for m in r.messages() if m.topic == "/joint_states")
    assert got == sorted(sent)
