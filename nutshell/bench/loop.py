"""`nutshell bench loop`: the lockstep loop across processes, against the same loop in one.

The loop: sim_node (arm7, RK4, dt = 1 ms, lockstep, starting at q = [0, 0.9, 0, 0.9, 0, 0, 0])
-> /joint_states(t_k) -> trajectory_node (no goal: it holds the first measured position)
-> /desired_state(t_k) -> controller_node (PD + gravity compensation, which holds the arm
there) -> /effort_command(t_k) -> sim_node steps to t_{k+1}.

- **across processes** (the figures ``steps_per_s``, ``rtf``, ``p50_step_us``,
  ``p99_step_us``): the three nodes as three OS processes (nutshell.launch) over local DDS
  (loopback, a fresh domain), and a probe subscriber to /joint_states in this process
  timestamping each arrival. A step's latency is the wall time between the arrivals of
  /joint_states(t_k) and /joint_states(t_{k+1}) (one full round trip through the three
  nodes); steps/s = steps / wall seconds over the measured window; rtf = steps/s x dt.
- **in one process** (``in_process_steps_per_s``, the upper bound): the *same three node
  objects* (SimNode, TrajectoryNode, ControllerNode) plus the same probe, in one
  SingleThreadedExecutor of this process (DDS still carries the messages, but no process
  boundary, no context switches between the nodes).

The first ``WARMUP`` simulated seconds are not measured (discovery, first messages).
"""

from __future__ import annotations

import os
import threading
import time
from typing import Any

import numpy as np

DT = 0.001  # [s]
SIM_SECONDS = 6.0  # [s] simulated per measurement
WARMUP = 0.5  # [s] simulated, not measured
Q_START = [0.0, 0.9, 0.0, 0.9, 0.0, 0.0, 0.0]
KP = [900.0, 2500.0, 600.0, 500.0, 50.0, 50.0, 8.0]
KD = [40.0, 140.0, 5.0, 18.0, 0.5, 0.5, 0.05]
LAUNCH_TIMEOUT = 60.0  # [s] wall


def node_parameters(sim_seconds: float) -> dict[str, dict[str, Any]]:
    """The parameters of the three nodes (same in both set-ups)."""
    return {
        "sim_node": {
            "robot": "arm7",
            "dt": DT,
            "integrator": "rk4",
            "initial_positions": Q_START,
            "duration": sim_seconds,
            "tf_every": 1000,
            "use_sim_time": True,
        },
        "trajectory_node": {"robot": "arm7", "profile": "quintic", "use_sim_time": True},
        "controller_node": {
            "robot": "arm7",
            "law": "pd_gravity",
            "kp": KP,
            "kd": KD,
            "use_sim_time": True,
        },
    }


class ArrivalProbe:
    """Records (stamp [ns], wall arrival [ns]) of every /joint_states message."""

    def __init__(self, node: Any) -> None:
        from ros_runtime.msg import JointState

        self.stamps: list[int] = []
        self.arrivals: list[int] = []
        self._lock = threading.Lock()
        node.create_subscription(JointState, "/joint_states", self._on_state, 10)

    def _on_state(self, msg: Any) -> None:
        now = time.perf_counter_ns()
        with self._lock:
            self.stamps.append(int(msg.header.stamp.sec) * 1_000_000_000 + msg.header.stamp.nanosec)
            self.arrivals.append(now)

    def figures(self, warmup_s: float = WARMUP) -> dict[str, float]:
        """`loop_figures` of what arrived so far."""
        with self._lock:
            stamps = np.asarray(self.stamps, dtype=np.int64)
            arrivals = np.asarray(self.arrivals, dtype=np.int64)
        return loop_figures(stamps, arrivals, warmup_s)


def loop_figures(
    stamps: np.ndarray, arrivals: np.ndarray, warmup_s: float = WARMUP, dt: float = DT
) -> dict[str, float]:
    """steps/s and step latencies [us] from /joint_states stamps [ns] and arrival times [ns].

    Only states stamped at or after ``warmup_s`` [s] of sim time count. steps/s = the sim
    steps between the first and last of them / the wall time between their arrivals; a
    step's latency = the arrival gap between two states exactly one ``dt`` apart (a state
    sent twice, or one missed, is not a step).
    """
    dt_ns = round(dt * 1e9)
    keep = stamps >= round(warmup_s * 1e9)
    stamps, arrivals = stamps[keep], arrivals[keep]
    if stamps.size < 10:
        raise RuntimeError(
            f"only {stamps.size} /joint_states after {warmup_s} s of sim time arrived"
        )
    consecutive = np.diff(stamps) == dt_ns
    latency_us = np.diff(arrivals)[consecutive] / 1e3
    steps = (stamps[-1] - stamps[0]) / dt_ns
    wall = (arrivals[-1] - arrivals[0]) / 1e9
    return {
        "steps_per_s": float(steps / wall),
        "p50_step_us": float(np.percentile(latency_us, 50)),
        "p99_step_us": float(np.percentile(latency_us, 99)),
    }


def across_processes(sim_seconds: float = SIM_SECONDS, *, domain_id: int) -> dict[str, float]:
    """The loop as three processes; the probe in this process (its own context, a thread)."""
    import ros_runtime as rt
    from nutshell.launch import Launch, NodeSpec, OutputSink
    from ros_runtime.private_context import new_context

    domain = domain_id
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    params = node_parameters(sim_seconds)
    specs = [
        NodeSpec(
            "trajectory_node", module="trajectory_node.node", parameters=params["trajectory_node"]
        ),
        NodeSpec(
            "controller_node", module="controller_node.node", parameters=params["controller_node"]
        ),
        NodeSpec("sim_node", module="sim_node.node", parameters=params["sim_node"], required=True),
    ]
    context: Any = new_context(domain_id=domain)
    probe_node: Any = rt.Node("bench_loop_probe", context=context)
    probe = ArrivalProbe(probe_node)
    executor: Any = rt.SingleThreadedExecutor(context=context)
    executor.add_node(probe_node)
    done = threading.Event()

    def spin() -> None:
        while not done.is_set() and context.ok():
            executor.spin_once(timeout_sec=0.05)

    thread = threading.Thread(target=spin, name="bench-loop-probe", daemon=True)
    thread.start()
    sink = OutputSink(echo=False)
    try:
        with Launch(specs, domain, output=sink) as launch:
            finished = launch.wait_until(
                lambda: launch.returncode("sim_node") is not None, LAUNCH_TIMEOUT
            )
            if not finished:
                raise RuntimeError(f"the loop did not finish within {LAUNCH_TIMEOUT:g} s")
    finally:
        done.set()
        thread.join(2.0)
        probe_node.destroy_node()
        context.try_shutdown()
    return probe.figures()


def in_one_process(sim_seconds: float = SIM_SECONDS, *, domain_id: int) -> dict[str, float]:
    """The same three node objects and the probe in one executor of this process."""
    import ros_runtime as rt
    from controller_node.node import ControllerNode
    from nutshell.launch.command_line import format_parameter_value
    from ros_runtime.private_context import new_context
    from sim_node.node import SimNode
    from trajectory_node.node import TrajectoryNode

    domain = domain_id
    params = node_parameters(sim_seconds)

    def cli(name: str) -> list[str]:
        out = ["--ros-args"]
        for key, value in params[name].items():
            out += ["-p", f"{key}:={format_parameter_value(value)}"]
        return out

    context: Any = new_context(domain_id=domain)
    executor: Any = rt.SingleThreadedExecutor(context=context)
    nodes: list[Any] = []
    try:
        probe_node: Any = rt.Node("bench_loop_probe", context=context)
        nodes.append(probe_node)
        probe = ArrivalProbe(probe_node)
        nodes.append(TrajectoryNode(context=context, cli_args=cli("trajectory_node")))
        nodes.append(ControllerNode(context=context, cli_args=cli("controller_node")))
        sim = SimNode(context=context, cli_args=cli("sim_node"))
        nodes.append(sim)
        for node in nodes:
            executor.add_node(node)
        sim.on_finished = lambda: executor.shutdown(timeout_sec=0.0)
        deadline = time.monotonic() + LAUNCH_TIMEOUT
        while not sim.finished and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
        if not sim.finished:
            raise RuntimeError(f"the in-process loop did not finish within {LAUNCH_TIMEOUT:g} s")
    finally:
        for node in nodes:
            node.destroy_node()
        context.try_shutdown()
    return probe.figures()


def run() -> dict[str, Any]:
    """Both set-ups in this run; the JSON of the issue."""
    from nutshell.experiment.runner import free_domain_id

    with free_domain_id() as domain:  # leased for both set-ups
        multi = across_processes(domain_id=domain)
        single = in_one_process(domain_id=domain)
    return {
        "steps_per_s": multi["steps_per_s"],
        "rtf": multi["steps_per_s"] * DT,
        "p50_step_us": multi["p50_step_us"],
        "p99_step_us": multi["p99_step_us"],
        "in_process_steps_per_s": single["steps_per_s"],
    }


def report(result: dict[str, Any]) -> str:
    ratio = result["steps_per_s"] / result["in_process_steps_per_s"]
    return "\n".join(
        [
            "lockstep loop sim_node -> trajectory_node -> controller_node, arm7, RK4, dt = 1 ms",
            f"  three processes over DDS: {result['steps_per_s']:.0f} steps/s "
            f"(real-time factor {result['rtf']:.2f}; target >= 1.0, aim >= 2.0)",
            f"  step latency (one round trip): p50 {result['p50_step_us']:.0f} us, "
            f"p99 {result['p99_step_us']:.0f} us",
            f"  same three node objects in one executor: {result['in_process_steps_per_s']:.0f}"
            f" steps/s (upper bound); across processes = {ratio:.2f} x that",
        ]
    )
