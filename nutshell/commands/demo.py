"""`nutshell demo`: the whole pipeline once, recorded, analysed and plotted (`make demo`).

Launches nutshell/scenarios/demo.yaml - arm7, a pose goal -> ik_node (plan) ->
trajectory_node (quintic) -> controller_node (computed torque) -> sim_node, lockstep - on a
fresh ROS domain with DDS on loopback only, records it under ``runs/<timestamp>/``, prints the
metrics from the bag and writes a PNG plot. The nodes' output goes to
``runs/<timestamp>/launch.log`` (``--verbose``: also to the terminal). The last two lines
are ``bag: <directory>`` and ``plot: <png path>``. Exit code 0 when the run ended cleanly
and the end effector reached the goal within 1 mm and 1 degree (from the bag), else 1.
"""

from __future__ import annotations

import argparse
import math
import os
import signal
import sys
import time
from pathlib import Path
from types import FrameType
from typing import Any

POSITION_TOLERANCE = 1e-3  # [m]
ORIENTATION_TOLERANCE = math.radians(1.0)  # [rad]


def register(sub: Any) -> None:
    """Add the `demo` command to the CLI."""
    parser: argparse.ArgumentParser = sub.add_parser(
        "demo",
        help="run the full pipeline once (pose goal -> IK -> trajectory -> control -> sim)",
        description=__doc__.split("\n\n", 1)[1] if __doc__ else None,
    )
    parser.add_argument("--root", default="runs", help="where runs/<timestamp>/ goes (runs)")
    parser.add_argument("--domain-id", type=int, help="ROS domain id (default: a fresh one)")
    parser.add_argument(
        "--verbose", action="store_true", help="also print the nodes' output here"
    )
    parser.set_defaults(func=_demo)


class _Tee:
    """A text stream writing to a file and, optionally, to another stream."""

    def __init__(self, file: Any, echo: Any | None) -> None:
        self.file = file
        self.echo = echo

    def write(self, text: str) -> int:
        self.file.write(text)
        if self.echo is not None:
            self.echo.write(text)
        return len(text)

    def flush(self) -> None:
        self.file.flush()
        if self.echo is not None:
            self.echo.flush()


def _out_dir(root: Path) -> Path:
    stamp = time.strftime("%Y%m%d-%H%M%S")
    out, n = root / stamp, 1
    while out.exists():
        n += 1
        out = root / f"{stamp}-{n}"
    return out


def _shown(path: Path) -> str:
    """``path`` relative to the working directory when it lies below it, else absolute."""
    try:
        return str(Path(path).resolve().relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)


def loopback_environment() -> None:
    """DDS on loopback only for this process and every node it starts."""
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    os.environ.pop("ROS_STATIC_PEERS", None)
    os.environ.pop("CYCLONEDDS_URI", None)  # ros_runtime then configures loopback itself


def _demo(args: argparse.Namespace) -> int:
    from bags.analyze import format_analysis
    from nutshell.experiment import domain_for_run, load_experiment, run_experiment
    from nutshell.launch import OutputSink, StopRequest
    from ros_runtime.backend import describe_backend

    start = time.monotonic()
    print(f"demo: ROS 2 backend {describe_backend()}", flush=True)
    loopback_environment()
    experiment = load_experiment("demo")
    out = _out_dir(Path(args.root))
    out.mkdir(parents=True)
    # the domain stays leased for the whole run: no other nutshell run on this machine takes it
    with domain_for_run(args.domain_id) as domain:
        print(
            f"demo: {experiment.description}\n"
            f"demo: ROS domain {domain} on loopback; recording into {out}/ "
            f"(node output: {out / 'launch.log'})",
            flush=True,
        )
        stop = StopRequest()

        def on_signal(signum: int, frame: FrameType | None) -> None:
            stop.request(signum)

        previous = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
        with open(out / "launch.log", "w", encoding="utf-8") as log:
            stream = _Tee(log, sys.stdout if args.verbose else None)
            sink = OutputSink(stdout=stream, stderr=stream)  # type: ignore[arg-type]
            try:
                report = run_experiment(experiment, out, domain_id=domain, output=sink, stop=stop)
            finally:
                for sig, handler in previous.items():
                    signal.signal(sig, handler)
    run = report.runs[0]
    wall = time.monotonic() - start
    if run.analysis is None or run.summary is None:
        print(f"demo: FAILED: {run.reason} (exit code {run.exit_code}); no metrics: {run.error}")
        tail = (out / "launch.log").read_text(encoding="utf-8").splitlines()[-15:]
        print("demo: last lines of the launch log:\n  " + "\n  ".join(tail))
        print(f"bag: {_shown(run.bag)}")
        print(f"plot: {_shown(out / (run.name + '.png'))}")
        return 1
    print(format_analysis(run.analysis))
    pos = run.summary["final_position_error_m"]
    ori = run.summary["final_orientation_error_rad"]
    reached = (
        pos is not None
        and ori is not None
        and pos <= POSITION_TOLERANCE
        and ori <= ORIENTATION_TOLERANCE
    )
    ok = run.exit_code == 0 and reached
    verdict = "goal reached" if reached else "goal NOT reached"
    pos_text = "-" if pos is None else f"{pos * 1e3:.4f} mm"
    ori_text = "-" if ori is None else f"{math.degrees(ori):.4f} deg"
    print(
        f"demo: {verdict}: final end-effector error {pos_text}, {ori_text} "
        f"(tolerance 1 mm, 1 deg); launch: {run.reason}; {wall:.1f} s wall"
    )
    plot = report.plots.get(f"plot {run.name}", out / f"{run.name}.png")
    print(f"bag: {_shown(run.bag)}")
    print(f"plot: {_shown(plot)}")
    if stop.is_set():
        return 128 + (stop.signum or signal.SIGINT)
    return 0 if ok else 1
