"""An rclpy subscriber that counts the messages of one topic (a helper of tests/ros).

``python -m tests.ros.count_messages TOPIC``: prints ``ready`` once subscribed, ``matched``
once a publisher of the topic is in the graph, and ``count N`` every 0.1 s and at exit
(SIGINT). Reliable, keep last 10000: every sample a reliable publisher sends is kept.
"""

from __future__ import annotations

import contextlib
import sys
from typing import Any

import rclpy
import rclpy.executors
import rclpy.qos
from rosidl_runtime_py.utilities import get_message


def main(args: list[str]) -> int:
    topic, type_name = args[0], (args[1] if len(args) > 1 else "sensor_msgs/msg/JointState")
    rclpy.init()
    node = rclpy.create_node("nutshell_test_counter")
    count = [0]
    matched = [False]

    def on_message(_msg: Any) -> None:
        count[0] += 1

    qos = rclpy.qos.QoSProfile(depth=10000, reliability=rclpy.qos.ReliabilityPolicy.RELIABLE)
    node.create_subscription(get_message(type_name), topic, on_message, qos, raw=True)
    print("ready", flush=True)

    def report() -> None:
        if not matched[0] and node.count_publishers(topic) > 0:
            matched[0] = True
            print("matched", flush=True)
        print(f"count {count[0]}", flush=True)

    node.create_timer(0.1, report)
    with contextlib.suppress(KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
        rclpy.spin(node)
    print(f"count {count[0]}", flush=True)
    node.destroy_node()
    rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
