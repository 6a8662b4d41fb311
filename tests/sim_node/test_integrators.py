"""Integrators against closed forms: constant acceleration, the harmonic oscillator."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

from sim_node.integrators import (
    INTEGRATORS,
    RK4,
    Acceleration,
    ExplicitEuler,
    Integrator,
    SemiImplicitEuler,
)

Make = Callable[[float, int], Integrator]


def _constant(a: float) -> Acceleration:
    def accel(q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        return np.full_like(q, a)

    return accel


def _oscillator(q: np.ndarray, qd: np.ndarray) -> np.ndarray:
    return -q  # qdd = -omega^2 q with omega = 1


def _run(
    make: Make, q0: float, v0: float, h: float, n: int, accel: Acceleration
) -> tuple[np.ndarray, np.ndarray]:
    integrator: Integrator = make(h, 1)
    q, v = np.array([q0]), np.array([v0])
    qs, vs = [], []
    for _ in range(n):
        q, v, _a = integrator.step(q, v, accel)
        qs.append(q[0])
        vs.append(v[0])
    return np.array(qs), np.array(vs)


def test_names() -> None:
    assert set(INTEGRATORS) == {"euler", "semi_implicit_euler", "rk4"}


def test_constant_acceleration_discrete_closed_forms() -> None:
    # q'' = a: exact q = q0 + v0 t + a t^2 / 2. RK4 is exact for it; the Euler schemes
    # follow their own closed forms q0 + v0 t + a t (t -+ h) / 2.
    a, q0, v0, h, n = -9.81, 0.3, 1.5, 1e-3, 500
    t = h * np.arange(1, n + 1)
    q, v = _run(RK4, q0, v0, h, n, _constant(a))
    np.testing.assert_allclose(q, q0 + v0 * t + 0.5 * a * t**2, rtol=0, atol=1e-12)
    np.testing.assert_allclose(v, v0 + a * t, rtol=0, atol=1e-12)
    q, v = _run(SemiImplicitEuler, q0, v0, h, n, _constant(a))
    np.testing.assert_allclose(q, q0 + v0 * t + 0.5 * a * t * (t + h), rtol=0, atol=1e-12)
    np.testing.assert_allclose(v, v0 + a * t, rtol=0, atol=1e-12)
    q, v = _run(ExplicitEuler, q0, v0, h, n, _constant(a))
    np.testing.assert_allclose(q, q0 + v0 * t + 0.5 * a * t * (t - h), rtol=0, atol=1e-12)


def test_returns_start_acceleration() -> None:
    q, v = np.array([0.7]), np.array([0.2])
    for make in INTEGRATORS.values():
        _q, _v, a0 = make(1e-2, 1).step(q, v, _oscillator)
        assert a0[0] == -0.7


@pytest.mark.parametrize(
    ("make", "order"), [(ExplicitEuler, 1), (SemiImplicitEuler, 1), (RK4, 4)]
)
def test_convergence_order_on_oscillator(make: Make, order: int) -> None:
    # q = cos t: global error at t = 1 shrinks like h^order.
    errors = []
    for h in (0.01, 0.005):
        n = round(1.0 / h)
        q, _v = _run(make, 1.0, 0.0, h, n, _oscillator)
        errors.append(abs(q[-1] - np.cos(1.0)))
    observed = np.log2(errors[0] / errors[1])
    assert abs(observed - order) < 0.15


def test_energy_behaviour_on_oscillator() -> None:
    # E = (q^2 + qd^2) / 2: explicit Euler multiplies it by (1 + h^2) every step (secular growth),
    # symplectic Euler keeps it within O(h) of E0 for ever, RK4 loses O(h^5) per step.
    h, n = 0.01, 20000  # 200 s, ~32 periods
    energies = {}
    for name, make in INTEGRATORS.items():
        q, v = _run(make, 1.0, 0.0, h, n, _oscillator)
        energies[name] = 0.5 * (q**2 + v**2)
    np.testing.assert_allclose(energies["euler"][-1], 0.5 * (1 + h**2) ** n, rtol=1e-9)
    sie = energies["semi_implicit_euler"]
    assert np.max(np.abs(sie - 0.5)) <= 0.5 * h  # bounded by the O(h) modified-energy term
    # no secular growth: the last period's band equals the first period's band
    period = round(2 * np.pi / h)
    assert abs(np.max(sie[-period:]) - np.max(sie[:period])) < 1e-6
    assert np.max(np.abs(energies["rk4"] - 0.5)) < 1e-7


def _pendulums(q: np.ndarray, qd: np.ndarray) -> np.ndarray:
    # a nonlinear, coupled, velocity-dependent test field (three damped, coupled pendulums)
    accel: np.ndarray = -np.sin(q) - 0.3 * qd * np.abs(qd) + 0.5 * np.roll(q, 1) * qd
    return accel


def _textbook_rk4(x: np.ndarray, h: float, n: int) -> np.ndarray:
    """RK4 on the first-order system x = (q, qd), x' = (qd, f(q, qd)): the textbook tableau."""

    def field(x: np.ndarray) -> np.ndarray:
        return np.concatenate([x[n:], _pendulums(x[:n], x[n:])])

    k1 = field(x)
    k2 = field(x + h / 2 * k1)
    k3 = field(x + h / 2 * k2)
    k4 = field(x + h * k3)
    x_new: np.ndarray = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return x_new


def test_rk4_equals_the_first_order_tableau() -> None:
    # the Nystrom form with matrix-product stages is the same method as RK4 on x = (q, qd)
    n, h = 3, 0.01
    rk4 = RK4(h, n)
    q, qd = np.array([0.4, -1.2, 2.0]), np.array([1.5, 0.3, -0.7])
    x = np.concatenate([q, qd])
    for _ in range(200):
        q, qd, _a = rk4.step(q, qd, _pendulums)
        x = _textbook_rk4(x, h, n)
        np.testing.assert_allclose(np.concatenate([q, qd]), x, rtol=1e-13, atol=1e-13)


def test_rk4_returns_fresh_arrays_and_ignores_stale_stages() -> None:
    n, h = 3, 0.01
    q0, qd0 = np.array([0.4, -1.2, 2.0]), np.array([1.5, 0.3, -0.7])
    calls = 0

    def poisoned(q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        nonlocal calls
        calls += 1
        return np.full(n, np.nan) if calls == 2 else _pendulums(q, qd)

    rk4 = RK4(h, n)
    bad_q, _bad_qd, _a = rk4.step(q0, qd0, poisoned)  # NaN from stage 2 on fills the scratch
    assert np.isnan(bad_q).all()
    q1, qd1, a1 = rk4.step(q0, qd0, _pendulums)
    kept = (q1.copy(), qd1.copy(), a1.copy())
    fresh = RK4(h, n).step(q0, qd0, _pendulums)
    for ours, clean in zip((q1, qd1, a1), fresh, strict=True):
        np.testing.assert_array_equal(ours, clean)  # no stale NaN entered any stage
    rk4.step(q1, qd1, _pendulums)  # a further step must not overwrite what the last one returned
    for array, copy in zip((q1, qd1, a1), kept, strict=True):
        np.testing.assert_array_equal(array, copy)
