"""Run an experiment: each run as a launch (nutshell.launch.run_scenario), one after the
other on the same ROS domain, each recorded into ``OUT/<run>``; then the report.

    from nutshell.experiment import load_experiment, run_experiment
    report = run_experiment(load_experiment("setpoint"), Path("runs/setpoint"), domain_id=42)
    print(report.text())
"""

from __future__ import annotations

import contextlib
import os
import random
import time
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

from nutshell.domain_lease import lease_domain_id
from nutshell.experiment.report import ExperimentReport, RunReport, build_report
from nutshell.experiment.spec import Experiment, ExperimentError
from nutshell.launch import OutputSink, StopRequest, run_scenario

MAX_DOMAIN_ID = 232


def fresh_domain_id(seed: int | None = None) -> int:
    """A candidate ROS domain id for a new run (`free_domain_id` checks it is unused): a
    pseudo-random id in 101..232 from the pid and the clock (``ROS_DOMAIN_ID`` is not
    consulted; 0..100 are left to the usual defaults)."""
    rng = random.Random(seed if seed is not None else (os.getpid() << 20) ^ time.time_ns())
    return rng.randint(101, MAX_DOMAIN_ID)


def domain_in_use(domain_id: int, listen: float = 0.5) -> bool:
    """Whether any ROS node or DDS topic shows up on ``domain_id`` within ``listen`` [s]
    (a private ros_runtime context on loopback, like every node of this project)."""
    import ros_runtime as rt
    from ros_runtime.private_context import private_context

    with private_context(domain_id=domain_id) as context:
        node: Any = rt.Node("nutshell_domain_probe", context=context)
        executor: Any = rt.SingleThreadedExecutor(context=context)
        executor.add_node(node)
        deadline = time.monotonic() + listen
        try:
            while True:
                executor.spin_once(timeout_sec=0.05)
                others = [n for n in node.get_node_names() if n != "nutshell_domain_probe"]
                if others or node.get_topic_names_and_types():
                    return True
                if time.monotonic() >= deadline:
                    return False
        finally:
            node.destroy_node()


@contextlib.contextmanager
def free_domain_id(attempts: int = 8, listen: float = 0.5) -> Iterator[int]:
    """Hold a ROS domain id for a run: leased (`nutshell.domain_lease`), so no other nutshell
    run on this machine takes it while the ``with`` block runs, and a `fresh_domain_id` on
    which nothing answers within ``listen`` [s] (up to ``attempts`` candidates; the last one
    is taken if all are busy)."""
    with contextlib.ExitStack() as leases:  # busy candidates stay leased until the end
        for attempt in range(attempts):
            domain = leases.enter_context(lease_domain_id(fresh_domain_id()))
            if attempt == attempts - 1 or not domain_in_use(domain, listen):
                yield domain
                return


def domain_for_run(domain_id: int | None) -> contextlib.AbstractContextManager[int]:
    """``domain_id`` when given, else a `free_domain_id` held for the ``with`` block."""
    return contextlib.nullcontext(domain_id) if domain_id is not None else free_domain_id()


def default_out_dir(name: str, root: Path = Path("runs")) -> Path:
    """``runs/<name>_<YYYYmmdd-HHMMSS>`` (a suffix ``-N`` if that exists already)."""
    stamp = time.strftime("%Y%m%d-%H%M%S")
    base = root / f"{name}_{stamp}"
    out, n = base, 1
    while out.exists():
        n += 1
        out = base.with_name(f"{base.name}-{n}")
    return out


def run_experiment(
    experiment: Experiment,
    out_dir: Path,
    *,
    runs: Sequence[str] | None = None,
    domain_id: int | None = None,
    duration: float | None = None,
    output: OutputSink | None = None,
    stop: StopRequest | None = None,
) -> ExperimentReport:
    """Make the selected runs (all by default) and build the report in ``out_dir``.

    No run's bag directory ``out_dir/<run>`` may exist yet (bags are never overwritten).
    ``duration`` overrides every run's duration (see `Experiment.scenario`). A run that fails
    still gets a row in the report; a stop request (Ctrl-C) ends the experiment after the
    current run.
    """
    selected = experiment.select(runs)
    for spec in selected:
        if (out_dir / spec.name).exists():
            raise ExperimentError(
                f"{out_dir / spec.name}: exists already; experiments never overwrite a bag"
            )
    out_dir.mkdir(parents=True, exist_ok=True)
    with domain_for_run(domain_id) as domain:
        stop = stop or StopRequest()
        reports: list[RunReport] = []
        for spec in selected:
            bag = (out_dir / spec.name).resolve()
            scenario = experiment.scenario(spec, bag, duration=duration)
            start = time.monotonic()
            result = run_scenario(scenario, domain_id=domain, output=output, stop=stop)
            reports.append(
                RunReport(
                    name=spec.name,
                    description=spec.description,
                    bag=bag,
                    exit_code=result.exit_code,
                    reason=result.reason,
                    wall_s=time.monotonic() - start,
                )
            )
            if stop.is_set():
                break
    return build_report(experiment, reports, out_dir)
