"""`nutshell bench sim`: the JSON the issue asks for, and baselines that do the same physics."""

import json
from collections.abc import Callable

import numpy as np
import pytest

import robot_model
from nutshell.bench import sim
from nutshell.cli import main
from sim_node.simulator import Simulator


@pytest.fixture
def quick(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(sim, "STEPS", 200)
    monkeypatch.setattr(sim, "SEGMENT", 100)
    monkeypatch.setattr(sim, "ROUNDS", 1)


BARE_LOOPS = [("rk4", sim._bare_rk4), ("semi_implicit_euler", sim._bare_semi_implicit)]


@pytest.mark.parametrize(("integrator", "loop"), BARE_LOOPS)
def test_bare_loops_integrate_what_the_simulator_integrates(
    integrator: str, loop: Callable[..., np.ndarray]
) -> None:
    # the baseline must do the same work: same scheme, same state after 0.3 s (to rounding),
    # here with 80 % of the holding torque so that the arm sags and the check means something
    robot = robot_model.load("arm7")
    sag = 0.8 * robot.gravity(sim.Q_START)
    ours = Simulator(robot, dt=sim.DT, integrator=integrator, position_limits=False)
    ours.reset(sim.Q_START)
    for _ in range(300):
        ours.step(sag)
    model = robot.model
    q = loop(model, model.createData(), sim.Q_START.copy(), np.zeros(7), sag, 300)
    assert np.max(np.abs(q - sim.Q_START)) > 1e-2
    np.testing.assert_allclose(q, ours.q, rtol=0, atol=1e-9)


def test_cli_json_has_the_issue_schema(quick: None, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bench", "sim", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert set(result) == {"rk4", "semi_implicit_euler", "mujoco"}
    for name in ("rk4", "semi_implicit_euler"):
        row = result[name]
        assert {"steps_per_s", "rtf_at_1ms", "overhead_vs_pinocchio"} <= set(row)
        assert row["rtf_at_1ms"] == pytest.approx(row["steps_per_s"] * 1e-3)
        assert row["overhead_vs_pinocchio"] == pytest.approx(
            row["bare_pinocchio_steps_per_s"] / row["steps_per_s"]
        )
        assert row["integrator_only_steps_per_s"] > 0.0
    if result["mujoco"] is not None:  # mujoco is in the reference extra
        assert result["mujoco"]["max_abs_q_diff_after_1s"] < 1e-9
    text = sim.report(result)
    assert "rk4" in text and "semi_implicit_euler" in text
