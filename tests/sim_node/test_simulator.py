"""The simulator against independent truth: energy, closed forms, the pendulum, ABA; guards."""

from __future__ import annotations

from typing import Any
from xml.etree import ElementTree

import numpy as np
import pytest

from sim_node.errors import SimConfigError, SimDivergedError, SimInputError
from sim_node.friction import Friction
from sim_node.simulator import Simulator
from tests.sim_node.conftest import PENDULUM_COM, PENDULUM_INERTIA, PENDULUM_MASS

Q_SWING = np.array([0.0, 0.9, 0.0, 0.9, 0.0, 0.0, 0.0])  # the lecture's set-point, as a start
# arm7 hangs down at q = [0, pi, 0, 0, 0, 0, 0]; a swing of every joint around that posture
Q_HANG = np.array([0.0, np.pi, 0.0, 0.0, 0.0, 0.0, 0.0])
SWING = np.array([0.15, -0.25, 0.2, 0.3, 0.25, -0.2, 0.15])
Q_HANG_SWING = Q_HANG + SWING


def _energy(robot: Any, q: np.ndarray, qd: np.ndarray) -> float:
    return float(robot.kinetic_energy(q, qd) + robot.potential_energy(q))


def _swing(
    arm7: Any, integrator: str, seconds: float, q0: np.ndarray, dt: float = 1e-3
) -> np.ndarray:
    """Signed energy error E(t) - E0 [J] of arm7 swinging freely (zero effort, no friction,
    no stops: the swing leaves the joint ranges), one entry per step."""
    sim = Simulator(arm7, dt=dt, integrator=integrator, position_limits=False)
    sim.reset(q0)
    e0 = _energy(arm7, sim.q, sim.qd)
    zero = np.zeros(7)
    n = round(seconds / dt)
    errors = np.empty(n)
    for k in range(n):
        sim.step(zero)
        errors[k] = sim.energy() - e0
    # sim.energy() against robot_model's energies (independent code path)
    assert sim.energy() == pytest.approx(_energy(arm7, sim.q, sim.qd), rel=1e-12, abs=1e-12)
    assert np.max(np.abs(sim.q - q0)) > 0.3  # it did swing
    return errors


def test_rk4_conserves_energy_10s(arm7: Any) -> None:
    e0 = _energy(arm7, Q_HANG_SWING, np.zeros(7))
    errors = _swing(arm7, "rk4", 10.0, Q_HANG_SWING)
    assert np.max(np.abs(errors)) / abs(e0) <= 1e-6
    # also relative to the swing's own energy above the hanging rest, which does not depend on
    # where the world frame puts the zero of the potential
    assert np.max(np.abs(errors)) / (e0 - arm7.potential_energy(Q_HANG)) <= 1e-6


def test_rk4_energy_error_is_fourth_order(arm7: Any) -> None:
    # a twice larger swing for 2 s: halving dt shrinks the energy error ~2^4 = 16 times
    q0 = Q_HANG + 2.0 * SWING
    coarse = np.max(np.abs(_swing(arm7, "rk4", 2.0, q0, dt=2e-3)))
    fine = np.max(np.abs(_swing(arm7, "rk4", 2.0, q0, dt=1e-3)))
    assert 10.0 < coarse / fine < 25.0


def test_semi_implicit_euler_energy_bounded_10s(arm7: Any) -> None:
    e0 = _energy(arm7, Q_HANG_SWING, np.zeros(7))
    rel = _swing(arm7, "semi_implicit_euler", 10.0, Q_HANG_SWING) / abs(e0)
    assert np.max(np.abs(rel)) <= 1e-3
    # no secular growth: the trend of the error over the 10 s is far below the bound
    # (explicit Euler's trend on the same swing is ~4e-4 per second, see below)
    slope = np.polyfit(1e-3 * np.arange(1, rel.size + 1), rel, 1)[0]
    assert abs(slope) * 10.0 <= 2e-4


def test_explicit_euler_gains_energy(arm7: Any) -> None:
    # the contrast that shows the energy tests can fail: on the same 10 s swing forward Euler
    # pumps energy in, steadily, and leaves the bound that semi-implicit Euler keeps
    e0 = _energy(arm7, Q_HANG_SWING, np.zeros(7))
    euler = _swing(arm7, "euler", 10.0, Q_HANG_SWING) / abs(e0)
    slope = np.polyfit(1e-3 * np.arange(1, euler.size + 1), euler, 1)[0]
    assert euler[-1] > 1e-3
    assert slope * 10.0 > 1e-3


@pytest.mark.parametrize("integrator", ["rk4", "semi_implicit_euler", "euler"])
def test_prismatic2_constant_force_closed_form(prismatic2: Any, integrator: str) -> None:
    # Lecture example 1: [[m1 + m2, m2], [m2, m2]] qdd = u - g with constant M and g, so
    # q(t) = q0 + qd0 t + a t^2 / 2 with a = M^-1 (u - g); the Euler schemes follow their
    # discrete closed forms (t -> t (t +- dt) for the quadratic term).
    urdf = ElementTree.fromstring(prismatic2.urdf)
    m1, m2 = (
        float(urdf.find(f"link[@name='{link}']/inertial/mass").get("value"))  # type: ignore[union-attr, arg-type]
        for link in ("carriage1", "carriage2")
    )
    mass = np.array([[m1 + m2, m2], [m2, m2]])
    q0 = np.clip(np.zeros(2), prismatic2.lower_limits, prismatic2.upper_limits)
    q0 = q0 + 0.1 * (np.asarray(prismatic2.upper_limits) - q0)
    qd0 = np.array([0.05, -0.02])
    u = np.array([1.5, -0.5])
    a = np.linalg.solve(mass, u - prismatic2.gravity(q0))
    dt = 1e-3
    sim = Simulator(prismatic2, dt=dt, integrator=integrator, position_limits=False)
    sim.reset(q0, qd0)
    shift = {"rk4": 0.0, "semi_implicit_euler": dt, "euler": -dt}[integrator]
    for k in range(1, 301):
        sim.step(u)
        t = k * dt
        np.testing.assert_allclose(sim.q, q0 + qd0 * t + 0.5 * a * t * (t + shift), atol=1e-12)
        np.testing.assert_allclose(sim.qd, qd0 + a * t, atol=1e-12)


def test_pendulum_small_angle_period(pendulum: Any) -> None:
    g = float(np.linalg.norm(pendulum.gravity_vector))
    pivot_inertia = PENDULUM_INERTIA + PENDULUM_MASS * PENDULUM_COM**2
    period = 2 * np.pi * np.sqrt(pivot_inertia / (PENDULUM_MASS * g * PENDULUM_COM))
    dt = 1e-3
    sim = Simulator(pendulum, dt=dt)
    sim.reset([0.01])
    qs = [sim.q[0]]
    for _ in range(round(5.5 * period / dt)):
        sim.step([0.0])
        qs.append(sim.q[0])
    q = np.array(qs)
    # upward zero crossings, linearly interpolated
    idx = np.flatnonzero((q[:-1] < 0) & (q[1:] >= 0))
    crossings = (idx + q[idx] / (q[idx] - q[idx + 1])) * dt
    measured = np.diff(crossings).mean()
    assert len(crossings) >= 4
    # the finite amplitude lengthens the period by theta0^2 / 16 = 6e-6
    assert measured == pytest.approx(period, rel=1e-4)


def test_gravity_only_motion_starts_with_aba_acceleration(arm7: Any) -> None:
    sim = Simulator(arm7)
    sim.reset(Q_SWING)
    sim.step(np.zeros(7))
    expected = arm7.forward_dynamics(Q_SWING, np.zeros(7), np.zeros(7))
    np.testing.assert_allclose(sim.qdd, expected, rtol=1e-12, atol=1e-12)
    # and that is the lecture's qdd = M^-1 (u - c - g) with u = 0, qd = 0
    lecture = np.linalg.solve(arm7.mass_matrix(Q_SWING), -arm7.gravity(Q_SWING))
    np.testing.assert_allclose(sim.qdd, lecture, rtol=1e-9, atol=1e-9)
    # one RK4 step from rest moves every joint by ~ qdd dt^2 / 2
    np.testing.assert_allclose(sim.q - Q_SWING, 0.5 * expected * 1e-6, rtol=1e-3, atol=1e-12)


def test_time_and_copies(arm7: Any) -> None:
    sim = Simulator(arm7, dt=2e-3)
    sim.reset(Q_SWING, t=1.5)
    for _ in range(10):
        sim.step(np.zeros(7))
    assert sim.t == 1.5 + 10 * 2e-3
    assert sim.steps == 10
    q = sim.q
    q[:] = 99.0
    assert not np.any(sim.q == 99.0)


def test_substeps_match_smaller_dt(arm7: Any) -> None:
    fine = Simulator(arm7, dt=1e-3, position_limits=False)
    coarse = Simulator(arm7, dt=4e-3, substeps=4, position_limits=False)
    fine.reset(Q_SWING)
    coarse.reset(Q_SWING)
    u = 0.5 * arm7.gravity(Q_SWING)
    for _ in range(100):
        coarse.step(u)
        for _ in range(4):
            fine.step(u)
    np.testing.assert_allclose(coarse.q, fine.q, atol=1e-10)
    np.testing.assert_allclose(coarse.qd, fine.qd, atol=1e-9)
    assert coarse.t == pytest.approx(fine.t)


def test_payload_changes_dynamics(arm7: Any) -> None:
    loaded = Simulator(arm7, payload_mass=2.0)
    loaded.reset(Q_SWING)
    loaded.step(np.zeros(7))
    expected = arm7.with_payload(2.0).forward_dynamics(Q_SWING, np.zeros(7), np.zeros(7))
    np.testing.assert_allclose(loaded.qdd, expected, rtol=1e-12, atol=1e-12)
    unloaded = arm7.forward_dynamics(Q_SWING, np.zeros(7), np.zeros(7))
    assert np.max(np.abs(expected - unloaded)) > 1e-3


def test_measure_noise_and_delay(arm7: Any) -> None:
    delay = 4
    std = np.array([0.0, 1e-3, 2e-3, 0.0, 0.0, 0.0, 5e-4])
    exact = Simulator(arm7, delay_steps=delay)
    noisy = Simulator(arm7, noise_std=std, seed=11)
    for sim in (exact, noisy):
        sim.reset(Q_SWING)
    history = [(exact.q, exact.qd)]
    errors = []
    for k in range(1, 401):
        exact.step(np.zeros(7))
        noisy.step(np.zeros(7))
        history.append((exact.q, exact.qd))
        q_meas, qd_meas = exact.measure()
        q_old, qd_old = history[max(0, k - delay)]
        assert np.array_equal(q_meas, q_old) and np.array_equal(qd_meas, qd_old)
        q_n, qd_n = noisy.measure()
        errors.append(np.concatenate([q_n - noisy.q, qd_n - noisy.qd]))
    err = np.array(errors)
    assert np.all(err[:, [0, 3, 4, 5, 7, 10, 11, 12]] == 0.0)
    for j in (1, 2, 6):
        assert err[:, j].std() == pytest.approx(std[j], rel=0.15)
        assert err[:, 7 + j].std() == pytest.approx(std[j], rel=0.15)


def test_velocity_noise_std_separate(arm7: Any) -> None:
    sim = Simulator(arm7, noise_std=1e-3, velocity_noise_std=0.0)
    sim.reset(Q_SWING)
    sim.step(np.zeros(7))
    q_m, qd_m = sim.measure()
    assert np.array_equal(qd_m, sim.qd) and not np.array_equal(q_m, sim.q)


def _run_bits(arm7: Any, seed: int) -> list[bytes]:
    sim = Simulator(
        arm7,
        friction=Friction(viscous=0.1, coulomb=0.2, breakaway=0.5),
        noise_std=1e-3,
        delay_steps=2,
        seed=seed,
        payload_mass=0.5,
    )
    sim.reset(Q_SWING)
    out = []
    for k in range(300):
        u = 3.0 * np.sin(0.01 * k + np.arange(7))
        sim.step(u)
        q_m, qd_m = sim.measure()
        out.append(sim.q.tobytes() + sim.qd.tobytes() + q_m.tobytes() + qd_m.tobytes())
    return out


def test_seeded_determinism_to_the_bit(arm7: Any) -> None:
    assert _run_bits(arm7, 3) == _run_bits(arm7, 3)
    assert _run_bits(arm7, 3) != _run_bits(arm7, 4)


def test_energy_is_kinetic_plus_potential(arm7: Any) -> None:
    sim = Simulator(arm7)
    qd = np.linspace(-1, 1, 7)
    sim.reset(Q_SWING, qd)
    assert sim.energy() == pytest.approx(_energy(arm7, Q_SWING, qd), rel=1e-12)


# --- guards ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"dt": 0.0}, r"dt = 0\.0: must be finite and > 0"),
        ({"dt": float("nan")}, r"dt = nan: must be finite and > 0"),
        ({"dt": "fast"}, r"dt: expected a positive number, got 'fast'"),
        ({"integrator": "verlet"}, r"integrator = 'verlet': must be one of \['euler', 'rk4'"),
        ({"substeps": 0}, r"substeps = 0: must be >= 1"),
        ({"substeps": 2.5}, r"substeps = 2\.5: must be an integer >= 1"),
        ({"delay_steps": -1}, r"delay_steps = -1: must be >= 0"),
        ({"seed": -3}, r"seed = -3: must be >= 0"),
        ({"noise_std": -0.1}, r"noise_std\[0\] = -0\.1: must be >= 0"),
        ({"noise_std": [0.1, 0.2]}, r"noise_std: expected a scalar or 7 values .* shape \(2,\)"),
        ({"velocity_noise_std": float("inf")}, r"velocity_noise_std\[0\] = inf: must be finite"),
        ({"payload_mass": -1.0}, r"payload_mass = -1\.0: must be finite and >= 0"),
        ({"payload_mass": "heavy"}, r"payload_mass: expected a number >= 0, got 'heavy'"),
        ({"friction": 0.3}, r"friction = 0\.3: must be None or a Friction"),
    ],
)
def test_config_guards(arm7: Any, kwargs: dict[str, Any], match: str) -> None:
    with pytest.raises(SimConfigError, match=match):
        Simulator(arm7, **kwargs)


def test_reset_guards(arm7: Any) -> None:
    sim = Simulator(arm7)
    with pytest.raises(SimInputError, match=r"q: expected shape \(7,\) .* got shape \(6,\)"):
        sim.reset(np.zeros(6))
    with pytest.raises(SimInputError, match=r"q\[2\] \(joint .*\) = nan: must be finite"):
        sim.reset([0.0, 0.9, float("nan"), 0.9, 0.0, 0.0, 0.0])
    with pytest.raises(SimInputError, match=r"qd\[0\] \(joint .*\) = inf: must be finite"):
        sim.reset(Q_SWING, [float("inf")] + [0.0] * 6)
    with pytest.raises(SimInputError, match=r"t = nan: must be finite"):
        sim.reset(Q_SWING, t=float("nan"))
    with pytest.raises(SimInputError, match=r"q: expected 7 numbers, got 'home'"):
        sim.reset("home")


def test_step_guards_leave_state_untouched(arm7: Any) -> None:
    sim = Simulator(arm7)
    sim.reset(Q_SWING)
    sim.step(np.ones(7))
    before = (sim.q, sim.qd, sim.qdd, sim.applied_effort, sim.t, sim.measure())
    bad_inputs = [
        (np.zeros(6), r"u: expected shape \(7,\) .* got shape \(6,\)"),
        (np.zeros((7, 1)), r"u: expected shape \(7,\) .* got shape \(7, 1\)"),
        ([0.0, 0.0, float("nan"), 0.0, 0.0, 0.0, 0.0], r"u\[2\] \(joint .*\) = nan: must be"),
        ([0.0] * 6 + [float("-inf")], r"u\[6\] \(joint .*\) = -inf: must be finite"),
        (["a"] * 7, r"u: expected 7 numbers"),
    ]
    for bad, match in bad_inputs:
        with pytest.raises(SimInputError, match=match):
            sim.step(bad)
        after = (sim.q, sim.qd, sim.qdd, sim.applied_effort, sim.t, sim.measure())
        for x, y in zip(before[:4], after[:4], strict=True):
            assert np.array_equal(x, y)
        assert before[4] == after[4]


def test_diverged_step_discarded(arm7: Any) -> None:
    sim = Simulator(arm7, saturate_effort=False, position_limits=False)
    sim.reset(Q_SWING)
    huge = np.full(7, 1e300)
    q, qd, effort, steps = sim.q, sim.qd, sim.applied_effort, sim.steps
    with pytest.raises(SimDivergedError, match=r"non-finite state .* step discarded"):
        for _ in range(5):
            q, qd, effort, steps = sim.q, sim.qd, sim.applied_effort, sim.steps
            sim.step(huge)
    assert np.all(np.isfinite(sim.q)) and np.all(np.isfinite(sim.qd))
    assert np.array_equal(sim.q, q) and np.array_equal(sim.qd, qd)
    assert np.array_equal(sim.applied_effort, effort) and sim.steps == steps


@pytest.mark.parametrize(
    "options",
    [
        {},
        {"integrator": "semi_implicit_euler"},
        {"substeps": 3},
        {"friction": Friction(viscous=0.01, coulomb=0.2, breakaway=0.5)},
    ],
)
@pytest.mark.filterwarnings("ignore:overflow encountered:RuntimeWarning")  # the state blows up
def test_diverged_step_restores_the_applied_effort(arm7: Any, options: dict[str, Any]) -> None:
    sim = Simulator(arm7, saturate_effort=False, position_limits=False, **options)
    sim.reset(Q_SWING)
    sim.step(np.ones(7))
    q, qd, qdd, steps = sim.q, sim.qd, sim.qdd, sim.steps
    with pytest.raises(SimDivergedError, match=r"non-finite state .* step discarded"):
        sim.step(np.full(7, 1e300))  # overflows in the first step
    assert np.array_equal(sim.applied_effort, np.ones(7))
    assert np.array_equal(sim.q, q) and np.array_equal(sim.qd, qd)
    assert np.array_equal(sim.qdd, qdd) and sim.steps == steps
    sim.step(np.ones(7))  # and the simulator goes on from the kept state
    assert sim.steps == steps + 1 and np.all(np.isfinite(sim.q))


def test_applied_effort_is_not_the_callers_array(arm7: Any) -> None:
    # the simulator keeps its own copy of u: a caller reusing its buffer changes nothing
    sim, twin = Simulator(arm7), Simulator(arm7)
    sim.reset(Q_SWING)
    twin.reset(Q_SWING)
    u = np.full(7, 0.5)
    for _ in range(20):
        sim.step(u)
        twin.step(np.full(7, 0.5))
        u[:] = 1e9  # scribble over the buffer after each step ...
        assert np.array_equal(sim.applied_effort, np.full(7, 0.5))
        u[:] = 0.5  # ... and refill it, as a control loop reusing one array does
    assert np.array_equal(sim.q, twin.q) and np.array_equal(sim.qd, twin.qd)
