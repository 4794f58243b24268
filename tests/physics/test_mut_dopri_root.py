"""The event's root finder: Illinois regula falsi converges where plain regula falsi stalls.

``dopri._root``'s contract (its docstring): for g(lo) > 0 >= g(hi) it returns a time with
g <= 0 within 1e-12 s (relative to the bracket) of where g falls through 0. Plain regula
falsi keeps one end of the bracket fixed on a strongly convex or concave g and only creeps
towards the root from the other side; Illinois halves the fixed end's value each time the
same side moves twice (Dowell & Jarratt 1971), which is what lets the bracket close. The
oracle is the root itself, known in closed form: g(t) = 1 − t^10 and g(t) = (2 − t)^10 − 1
both fall through 0 at t = 1 on [0, 2].
"""

from __future__ import annotations

import pytest

from atomic_models.physics.dopri import _root


def convex_side(t: float) -> float:
    """1 − t^10: regula falsi's secant lands near 0, so the low end moves and the high end stalls."""
    return 1.0 - t**10


def concave_side(t: float) -> float:
    """(2 − t)^10 − 1: the secant lands near 2, so the high end moves and the low end stalls."""
    return (2.0 - t) ** 10 - 1.0


@pytest.mark.parametrize("g", [convex_side, concave_side])
def test_the_root_is_found_to_1e_12_whichever_end_stalls(g) -> None:
    """Law: |root − 1| <= 1e-12 · 2 and g(root) <= 0, from the bracket [0, 2]."""
    t = _root(g, 0.0, g(0.0), 2.0, g(2.0))
    assert g(t) <= 0.0
    assert abs(t - 1.0) <= 2e-12


def test_a_root_at_the_bracket_end_is_that_end() -> None:
    """g(hi) = 0 exactly: hi is the crossing (g falls to 0 there), returned as it is."""
    assert _root(lambda t: 1.0 - t, 0.0, 1.0, 1.0, 0.0) == 1.0
