"""after_contact's bisection: with a broken speed bound the crossing is still found to tol.

A speed bound smaller than the true rate lets conservative advancement step past a level;
the bracket it stepped over is then bisected (``after_contact``'s docstring: a ``"deep"``
time is never after the crossing, an ``"apart"``/``"recovered"`` one never before it, both
within ``tol``). Linear signed distances, so each crossing is known by hand.
"""

from __future__ import annotations

import pytest

from atomic_models.physics.penetration import after_contact

TOL = 1.0 / 64.0


@pytest.mark.parametrize("lying_bound", [0.01, 0.001])
def test_deeper_at_an_eighth_of_a_metre_per_second(lying_bound: float) -> None:
    """Sd = -0.01 - t / 8 passes the 0.05 m floor at t = 0.32 s; the bound claims far less."""
    kind, t = after_contact(lambda t: -0.01 - t / 8, lying_bound, 0.0, 10.0, TOL, 0.05)
    assert kind == "deep"
    assert 0.32 - TOL <= t <= 0.32


@pytest.mark.parametrize("lying_bound", [0.01, 0.001])
def test_recovering_at_an_eighth_of_a_metre_per_second(lying_bound: float) -> None:
    """Sd = -0.04 + t / 8 gets shallower than recover = 0.02 m at t = 0.16 s."""
    found = after_contact(lambda t: -0.04 + t / 8, lying_bound, 0.0, 10.0, TOL, 0.05, 0.02)
    assert found is not None
    kind, t = found
    assert kind == "recovered"
    assert 0.16 <= t <= 0.16 + TOL
