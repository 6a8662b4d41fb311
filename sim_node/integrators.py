"""Fixed-step integrators for the second-order system qdd = f(q, qd).

The lecture: integrate qd = int qdd dt and q = int qd dt. Each integrator is built for one
step size ``h`` [s] and ``n`` joints; its ``step`` advances (q [rad|m], qd [rad/s|m/s]) by one step
and returns the new state together with the acceleration evaluated at the start of the step,
a0 = f(q, qd) [rad/s^2]:

- explicit Euler: q' = q + h qd,  qd' = qd + h f(q, qd)          (first order, gains energy)
- semi-implicit (symplectic) Euler: qd' = qd + h f(q, qd), q' = q + h qd'
  (first order, symplectic: energy error bounded, no secular drift)
- RK4: the classical fourth-order Runge-Kutta method on the state (q, qd).

The joints are revolute or prismatic (nq == nv), so positions integrate by addition.
The returned arrays are new (never a view of the integrator's scratch), so a caller may keep
them as its state.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Protocol

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]
Acceleration = Callable[[FloatArray, FloatArray], FloatArray]
State = tuple[FloatArray, FloatArray, FloatArray]


class Integrator(Protocol):
    """One fixed step of size ``h`` [s]: ``step(q, qd, accel) -> (q', qd', accel(q, qd))``."""

    h: float

    def step(self, q: FloatArray, qd: FloatArray, accel: Acceleration) -> State: ...


class _EulerScheme:
    """Shared set-up of the two first-order schemes: the step h [s], also as an (n,) array."""

    def __init__(self, h: float, n: int) -> None:
        self.h = h
        self._h = np.full(n, h)  # array * array skips numpy's scalar conversion (~0.15 us)


class ExplicitEuler(_EulerScheme):
    """Explicit (forward) Euler with step h [s]: q' = q + h qd, qd' = qd + h f(q, qd)."""

    def step(self, q: FloatArray, qd: FloatArray, accel: Acceleration) -> State:
        h = self._h
        a0 = accel(q, qd)
        return q + h * qd, qd + h * a0, a0


class SemiImplicitEuler(_EulerScheme):
    """Semi-implicit (symplectic) Euler with step h [s]: velocity first, then position with it."""

    def step(self, q: FloatArray, qd: FloatArray, accel: Acceleration) -> State:
        h = self._h
        a0 = accel(q, qd)
        qd_new = qd + h * a0
        return q + h * qd_new, qd_new, a0


class RK4:
    """The classical fourth-order Runge-Kutta step of size h [s] for n joints.

    The classical tableau on the state (q, qd), with the position stages written out
    (Nystrom form; identical to RK4 on the first-order system in exact arithmetic):

        a1 = f(q, qd)
        a2 = f(q + h/2 qd,                 qd + h/2 a1)
        a3 = f(q + h/2 qd + h^2/4 a1,      qd + h/2 a2)
        a4 = f(q + h qd + h^2/2 a2,        qd + h a3)
        q'  = q + h qd + h^2/6 (a1 + a2 + a3)
        qd' = qd + h/6 (a1 + 2 a2 + 2 a3 + a4)

    Every stage input (a position and a velocity) is a linear combination of the rows of
    K = [q; qd; a1; a2; a3; a4], so it is formed as one small matrix product with the stage's
    precomputed coefficients instead of ~20 separate vector operations: on a 7-joint arm the
    arithmetic around the four accelerations drops from ~8.5 us to ~4 us per step. Stage k
    only multiplies the rows it needs, so a stale row never enters the sum.
    """

    def __init__(self, h: float, n: int) -> None:
        self.h = h
        half, h2 = 0.5 * h, h * h
        self._k = np.zeros((6, n))  # rows: q, qd, a1, a2, a3, a4
        self._stage = np.empty((2, n))  # rows: the stage's position, velocity
        k, stage = self._k, self._stage
        self._k3, self._k4, self._k5 = k[:3], k[:4], k[:5]
        self._stage_q, self._stage_qd = stage[0], stage[1]
        self._c2 = np.array([[1.0, half, 0.0], [0.0, 1.0, half]])
        self._c3 = np.array([[1.0, half, half * half, 0.0], [0.0, 1.0, 0.0, half]])
        self._c4 = np.array([[1.0, h, 0.0, h * half, 0.0], [0.0, 1.0, 0.0, 0.0, h]])
        self._c_end = np.array(
            [
                [1.0, h, h2 / 6.0, h2 / 6.0, h2 / 6.0, 0.0],
                [0.0, 1.0, h / 6.0, h / 3.0, h / 3.0, h / 6.0],
            ]
        )
        self._shape = (2, n)

    def step(self, q: FloatArray, qd: FloatArray, accel: Acceleration) -> State:
        k, stage, dot = self._k, self._stage, np.dot
        stage_q, stage_qd = self._stage_q, self._stage_qd
        k[0] = q
        k[1] = qd
        a1 = k[2] = accel(q, qd)
        dot(self._c2, self._k3, out=stage)
        k[3] = accel(stage_q, stage_qd)
        dot(self._c3, self._k4, out=stage)
        k[4] = accel(stage_q, stage_qd)
        dot(self._c4, self._k5, out=stage)
        k[5] = accel(stage_q, stage_qd)
        new = dot(self._c_end, k, out=np.empty(self._shape))
        return new[0], new[1], a1


INTEGRATORS: dict[str, Callable[[float, int], Integrator]] = {
    "euler": ExplicitEuler,
    "semi_implicit_euler": SemiImplicitEuler,
    "rk4": RK4,
}
"""Integrator name (the simulator's ``integrator`` argument) -> constructor (h [s], n)."""

DAMPING_STABILITY_LIMIT: dict[str, float] = {
    "euler": 2.0,
    "semi_implicit_euler": 2.0,
    "rk4": 2.785,
}
"""Largest h * lambda for which the integrator is stable on a damped mode qdd = -lambda qd
(the real-axis extent of its stability region: |1 - h lambda| <= 1 for both Euler schemes,
whose velocity update is explicit; 2.785 for RK4)."""
