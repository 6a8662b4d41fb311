"""The scenario nutshell/scenarios/scara.yaml for ros2 launch.

    ros2 launch nutshell scara.launch.py [run:=RUN] [root:=DIR]

The launch description is generated from that scenario when ros2 launch loads this file
(nutshell.launch.launch_py.experiment_launch_description), so the YAML stays the one
definition of the run; ``ros2 launch nutshell scara.launch.py --show-args`` lists the runs.
"""

from typing import Any

from nutshell.launch.launch_py import experiment_launch_description


def generate_launch_description() -> Any:
    """The scenario's nodes, recorder and goals, as ``ros2 launch`` asks for them."""
    return experiment_launch_description("scara")
