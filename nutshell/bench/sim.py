"""`nutshell bench sim`: in-process simulator speed for arm7, against a bare Pinocchio loop.

For RK4 and semi-implicit Euler at dt = 1 ms, arm7 at the lecture's set-point
q0 = [0, 0.9, 0, 0.9, 0, 0, 0] under the constant effort u = g(q0) (default Simulator: joint
stops and effort saturation on; the cost of a step does not depend on the motion as long as
no joint rests on a stop):

- steps_per_s: Simulator.step calls per wall-clock second (best of several rounds);
- rtf_at_1ms: real-time factor = steps_per_s * 1 ms (simulated seconds per wall second);
- overhead_vs_pinocchio: our time per step / the time per step of the textbook loop a
  Pinocchio user writes for the same scheme (``pinocchio.aba`` with its default arguments,
  numpy vector operations, no checks), measured in the same run;
- integrator_only_steps_per_s / overhead_vs_integrator_only: sim_node's integrator on its own
  (the same arithmetic as the simulator, none of its input checks, effort saturation, joint
  stops or divergence test), so the cost of those is visible separately.

If ``mujoco`` is importable, the same URDF is stepped in MuJoCo (RK4, 1 ms, contacts and
joint limits disabled) as the external reference: its steps/s, its speed relative to our
RK4, and the largest joint-position difference to our RK4 trajectory after 1 s.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from typing import Any

import numpy as np

DT = 1e-3
STEPS = 5000  # per timed round (5 s of simulated time) ...
SEGMENT = 1000  # ... as 5 runs of 1 s from the start state: held at the (unstable) equilibrium
# much longer, the arm slowly falls off it onto its stops, and a joint resting on a stop costs
# another ~20 us per step (impact impulse and energy guard every step)
ROUNDS = 5
Q_START = np.array([0.0, 0.9, 0.0, 0.9, 0.0, 0.0, 0.0])
TARGETS = {"rk4": 50.0, "semi_implicit_euler": 150.0}  # real-time factors the issue asks for
MAX_OVERHEAD = 2.0


def _bare_rk4(
    model: Any, data: Any, q: np.ndarray, v: np.ndarray, u: np.ndarray, n: int
) -> np.ndarray:
    """The textbook RK4 (Nystrom form) on pinocchio.aba with numpy vector operations."""
    import pinocchio as pin

    aba, h = pin.aba, DT
    half = 0.5 * h
    for _ in range(n):
        a1 = aba(model, data, q, v, u)
        q2 = q + half * v
        a2 = aba(model, data, q2, v + half * a1, u)
        a3 = aba(model, data, q2 + (half * half) * a1, v + half * a2, u)
        q_h = q + h * v
        a4 = aba(model, data, q_h + (h * half) * a2, v + h * a3, u)
        a23 = a2 + a3
        a123 = a1 + a23
        q = q_h + (h * h / 6.0) * a123
        v = v + (h / 6.0) * (a123 + a23 + a4)
    return q


def _bare_semi_implicit(
    model: Any, data: Any, q: np.ndarray, v: np.ndarray, u: np.ndarray, n: int
) -> np.ndarray:
    """The textbook semi-implicit Euler loop on pinocchio.aba."""
    import pinocchio as pin

    aba, h = pin.aba, DT
    for _ in range(n):
        v = v + h * aba(model, data, q, v, u)
        q = q + h * v
    return q


def _integrator_only(robot: Any, integrator: str) -> Callable[[], None]:
    """sim_node's integrator stepping arm7 on its own, with the simulator's ABA call."""
    import pinocchio as pin

    from sim_node.dynamics import ABA_CONVENTION
    from sim_node.integrators import INTEGRATORS

    model = robot.model
    data = model.createData()
    hold = robot.gravity(Q_START)
    step = INTEGRATORS[integrator](DT, robot.nv).step
    aba = pin.aba

    def accel(q: np.ndarray, v: np.ndarray) -> np.ndarray:
        qdd: np.ndarray = aba(model, data, q, v, hold, ABA_CONVENTION)
        return qdd

    def run() -> None:
        for _ in range(STEPS // SEGMENT):
            q, v = Q_START.copy(), np.zeros(robot.nv)
            for _ in range(SEGMENT):
                q, v, _a = step(q, v, accel)

    return run


def _timed(run: Callable[[], None]) -> float:
    start = time.perf_counter()
    run()
    return time.perf_counter() - start


def _ours(robot: Any, integrator: str) -> Callable[[], None]:
    from sim_node.simulator import Simulator

    sim = Simulator(robot, dt=DT, integrator=integrator)
    hold = robot.gravity(Q_START)

    def run() -> None:
        step = sim.step
        for _ in range(STEPS // SEGMENT):
            sim.reset(Q_START)
            for _ in range(SEGMENT):
                step(hold)

    return run


def _bare(robot: Any, integrator: str) -> Callable[[], None]:
    model = robot.model
    data = model.createData()
    loop = _bare_rk4 if integrator == "rk4" else _bare_semi_implicit
    hold = robot.gravity(Q_START)

    def run() -> None:
        for _ in range(STEPS // SEGMENT):
            loop(model, data, Q_START.copy(), np.zeros(robot.nv), hold, SEGMENT)

    return run


def _mujoco_model(robot: Any) -> tuple[Any, Any, np.ndarray]:
    """(MjModel, MjData, qpos address of each robot joint) or raise with the reason."""
    import mujoco

    model = mujoco.MjModel.from_xml_string(robot.urdf)
    model.opt.timestep = DT
    model.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    model.opt.gravity[:] = np.asarray(robot.gravity_vector, dtype=float)
    model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONTACT)
    model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_LIMIT)
    model.dof_damping[:] = 0.0
    model.dof_frictionloss[:] = 0.0
    model.dof_armature[:] = 0.0
    addresses = np.array([model.joint(name).qposadr[0] for name in robot.joint_names])
    return model, mujoco.MjData(model), addresses


def _mujoco(robot: Any, ours_rk4_steps_per_s: float) -> tuple[dict[str, Any] | None, str]:
    try:
        import mujoco
    except ImportError:
        return None, "mujoco is not installed"
    try:
        model, data, addr = _mujoco_model(robot)
    except Exception as exc:  # report why MuJoCo cannot load the URDF
        return None, f"MuJoCo could not load the arm7 URDF: {exc}"
    if model.nv != robot.nv:
        return None, f"MuJoCo made {model.nv} dofs of the arm7 URDF, expected {robot.nv}"

    def run() -> None:
        mujoco.mj_resetData(model, data)
        data.qpos[addr] = Q_START
        for _ in range(STEPS):
            mujoco.mj_step(model, data)

    best = min(_timed(run) for _ in range(ROUNDS))
    steps_per_s = STEPS / best

    # trajectory agreement after 1 s
    from sim_node.simulator import Simulator

    mujoco.mj_resetData(model, data)
    data.qpos[addr] = Q_START
    sim = Simulator(robot, dt=DT, integrator="rk4", position_limits=False)
    sim.reset(Q_START)
    zero = np.zeros(robot.nv)
    for _ in range(round(1.0 / DT)):
        mujoco.mj_step(model, data)
        sim.step(zero)
    deviation = float(np.max(np.abs(data.qpos[addr] - sim.q)))
    return {
        "steps_per_s": steps_per_s,
        "rtf_at_1ms": steps_per_s * DT,
        "integrator": "RK4",
        "speed_vs_ours_rk4": steps_per_s / ours_rk4_steps_per_s,
        "max_abs_q_diff_after_1s": deviation,
    }, ""


def run() -> dict[str, Any]:
    """Measure; returns {"rk4": {...}, "semi_implicit_euler": {...}, "mujoco": {...} | None}."""
    import robot_model

    robot = robot_model.load("arm7")
    result: dict[str, Any] = {}
    for integrator in ("rk4", "semi_implicit_euler"):
        ours, bare = _ours(robot, integrator), _bare(robot, integrator)
        only = _integrator_only(robot, integrator)
        ours_times, bare_times, only_times = [], [], []
        for _ in range(ROUNDS):  # interleaved, so all see the same machine load
            ours_times.append(_timed(ours))
            bare_times.append(_timed(bare))
            only_times.append(_timed(only))
        best, best_bare, best_only = min(ours_times), min(bare_times), min(only_times)
        steps_per_s = STEPS / best
        result[integrator] = {
            "steps_per_s": steps_per_s,
            "rtf_at_1ms": steps_per_s * DT,
            "overhead_vs_pinocchio": best / best_bare,
            "bare_pinocchio_steps_per_s": STEPS / best_bare,
            "integrator_only_steps_per_s": STEPS / best_only,
            "overhead_vs_integrator_only": best / best_only,
        }
    result["mujoco"], reason = _mujoco(robot, result["rk4"]["steps_per_s"])
    if reason:  # the JSON only says null; say why on stderr
        print(f"bench sim: mujoco reference skipped: {reason}", file=sys.stderr)
    return result


def report(result: dict[str, Any]) -> str:
    """Human-readable table of :func:`run`'s result."""
    lines = [
        "sim: arm7, dt = 1 ms, u = g(q0) at q0 = [0, 0.9, 0, 0.9, 0, 0, 0], "
        f"best of {ROUNDS} x {STEPS} steps, baseline: the textbook loop on pinocchio.aba",
        f"{'integrator':<22}{'steps/s':>12}{'RTF':>10}{'target':>9}{'overhead':>10}{'max':>6}"
        f"{'bare steps/s':>16}{'integrator only':>17}",
    ]
    for name in ("rk4", "semi_implicit_euler"):
        r = result[name]
        ok = r["rtf_at_1ms"] >= TARGETS[name] and r["overhead_vs_pinocchio"] <= MAX_OVERHEAD
        verdict = "ok" if ok else "MISSED"
        lines.append(
            f"{name:<22}{r['steps_per_s']:>12.0f}{r['rtf_at_1ms']:>9.1f}x{TARGETS[name]:>8.0f}x"
            f"{r['overhead_vs_pinocchio']:>9.2f}x{MAX_OVERHEAD:>5.1f}x  {verdict:<7}"
            f"{r['bare_pinocchio_steps_per_s']:>12.0f}{r['integrator_only_steps_per_s']:>11.0f} "
            f"(ours {r['overhead_vs_integrator_only']:.2f}x)"
        )
    mj = result.get("mujoco")
    if mj is None:
        lines.append("mujoco: not available (reason printed on stderr)")
    else:
        lines.append(
            f"{'mujoco (RK4)':<22}{mj['steps_per_s']:>12.0f}{mj['rtf_at_1ms']:>9.1f}x   "
            f"{mj['speed_vs_ours_rk4']:.2f}x our RK4 speed; max |q_mujoco - q_ours| after 1 s: "
            f"{mj['max_abs_q_diff_after_1s']:.2e} rad"
        )
    return "\n".join(lines)
