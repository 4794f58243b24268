"""Dormand–Prince step by step against scipy's RK45: the same steps, nodes and interpolant.

``dopri.integrate`` implements what scipy's ``solve_ivp(method="RK45")`` does (its docstring:
Hairer, Nørsett & Wanner's starting step (II.4), the RMS error norm of atol + rtol max(|y0|,
|y1|), the factor 0.9 err^(-1/5) clipped to [0.2, 10], no growth right after a rejection,
the order-4 continuous extension), so scipy, an independent implementation of the same
method, is the oracle for every accepted step time, node state and interpolated state, not
only for the end state (``test_dopri.py``). The stiff-ish problem has rejected steps
(scipy's function count exceeds six per accepted step).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from atomic_models.physics.dopri import integrate


def damped_pendulum(t: float, y: Sequence[float]) -> list[float]:
    """A damped pendulum (non-linear, autonomous)."""
    return [y[1], -math.sin(y[0]) - 0.3 * y[1]]


def forced_relaxation(t: float, y: Sequence[float]) -> list[float]:
    """Y' = -k (y - cos t), stiff enough at k = 200 for the controller to reject steps."""
    return [-200.0 * (y[0] - math.cos(t)), y[0]]


CASES = [
    (damped_pendulum, [1.0, 0.0], 10.0, 1e-6, 1e-9),
    (forced_relaxation, [0.0, 0.0], 3.0, 1e-4, 1e-7),
    (forced_relaxation, [2.0, -1.0], 1.0, 1e-8, 1e-10),
]


@pytest.mark.parametrize(("f", "y0", "t_end", "rtol", "atol"), CASES)
def test_every_accepted_step_is_scipys(f, y0, t_end, rtol, atol) -> None:  # type: ignore[no-untyped-def]
    """The node times and states agree with solve_ivp's, node by node, to rounding."""
    sol, t_event, y_end = integrate(f, y0, t_end, rtol, atol, lambda y: 1.0)
    ref = solve_ivp(f, (0.0, t_end), y0, method="RK45", rtol=rtol, atol=atol, dense_output=True)
    assert t_event is None
    assert len(sol.ts) == len(ref.t)
    np.testing.assert_allclose(sol.ts, ref.t, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(np.array(sol.ys).T, ref.y, rtol=1e-8, atol=1e-10)
    np.testing.assert_allclose(y_end, ref.y[:, -1], rtol=1e-8, atol=1e-10)
    for k in range(len(sol.ts) - 1):
        for frac in (0.25, 0.5, 0.875):
            t = sol.ts[k] + frac * (sol.ts[k + 1] - sol.ts[k])
            np.testing.assert_allclose(sol.state(t, k), ref.sol(t), rtol=1e-8, atol=1e-10)


def test_the_stiff_case_has_rejected_steps() -> None:
    """The case meant to exercise the rejection rules does reject (scipy's count says so)."""
    ref = solve_ivp(forced_relaxation, (0.0, 3.0), [0.0, 0.0], method="RK45", rtol=1e-4, atol=1e-7)
    assert ref.nfev > 6 * (len(ref.t) - 1) + 2
