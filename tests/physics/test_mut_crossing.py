"""crossing_time's quadratic roots and its crossings, worked by hand.

``_roots`` solves a u² + b u + c = 0 (simple real roots, increasing; |a| < 1e-15 is linear and
|b| <= 1e-15 then no root); ``crossing_time`` finds where h = w·gap − off − T·closing changes
sign, gap = s_leader − s_follower − offset: for constant speeds a line, for a braking
follower a parabola, both solved here by hand.
"""

from __future__ import annotations

import math

import pytest

from atomic_models.physics import PathLeg
from atomic_models.physics.crossing import _roots, crossing_time
from coupled_models import DEMO_SCENARIO, load_scenario
from devs_crash import INFINITY

ROUTE = load_scenario(DEMO_SCENARIO).grid().route("west_east")


def test_roots_linear_quadratic_double_and_none() -> None:
    """Known answers: 2u - 4 → [2]; u² - 5u + 6 → [2, 3]; (u - 1)² → none (double); u² + 1 → none."""
    assert _roots(0.0, 2.0, -4.0) == [2.0]
    assert _roots(1.0, -5.0, 6.0) == [2.0, 3.0]
    assert _roots(-1.0, 5.0, -6.0) == [2.0, 3.0]
    assert _roots(1.0, -2.0, 1.0) == []
    assert _roots(1.0, 0.0, 1.0) == []
    assert _roots(2.0, 0.0, 0.0) == []  # a double root at 0
    assert _roots(1.0, -1.0, 0.0) == [0.0, 1.0]


def test_roots_small_coefficients_from_both_sides_of_1e_15() -> None:
    """|a| < 1e-15 counts as linear, |b| <= 1e-15 then as constant (no root)."""
    assert _roots(0.0, 1e-15, 1.0) == []
    assert _roots(0.0, -1e-15, 1.0) == []
    b = math.nextafter(1e-15, 1.0)
    assert _roots(0.0, b, -b) == [1.0]
    a = math.nextafter(1e-15, 0.0)
    assert _roots(a, 2.0, -4.0) == [2.0]  # the tiny quadratic term ignored
    assert _roots(1e-15, 2.0, -4.0) == pytest.approx([-2e15, 2.0], rel=1e-9)


def _leg(s0: float, v0: float, a: float = 0.0, v_limit: float = 30.0) -> PathLeg:
    return PathLeg("car", 0.0, ROUTE, s0, v0, a, v_limit)


def test_a_gap_threshold_crossed_at_constant_speeds() -> None:
    """20 m/s towards a car at rest 100 m ahead, offset 4 m: gap = 96 - 20 t = 30 at 3.3 s."""
    t = crossing_time(_leg(-50.0, 20.0), _leg(50.0, 0.0), 4.0, (1.0, 30.0, 0.0), 0.0)
    assert t == pytest.approx(3.3, abs=1e-9)
    assert t >= 3.3 - 1e-12  # the crossing is reported once h has changed sign


def test_a_ttc_threshold_and_a_later_start() -> None:
    """H = gap - 2 closing = 96 - 20 t - 40: 2.8 s; searched from 1 s: the same 2.8 s."""
    f, lead = _leg(-50.0, 20.0), _leg(50.0, 0.0)
    assert crossing_time(f, lead, 4.0, (1.0, 0.0, 2.0), 0.0) == pytest.approx(2.8, abs=1e-9)
    assert crossing_time(f, lead, 4.0, (1.0, 0.0, 2.0), 1.0) == pytest.approx(2.8, abs=1e-9)


def test_a_braking_follower_crosses_where_the_parabola_does() -> None:
    """Follower 20 m/s braking at 4 m/s² (stops at 5 s, 50 m), leader at rest 100 m ahead.

    gap(t) = 96 - 20 t + 2 t²; gap = 60 at 2 t² - 20 t + 36 = 0, t = 5 - sqrt(7).
    """
    f, lead = _leg(-50.0, 20.0, -4.0), _leg(50.0, 0.0)
    t = crossing_time(f, lead, 4.0, (1.0, 60.0, 0.0), 0.0)
    assert t == pytest.approx(5.0 - math.sqrt(7.0), abs=1e-9)
    # the gap never falls below 46 m (at rest after 5 s): a 40 m threshold is never crossed
    assert crossing_time(f, lead, 4.0, (1.0, 40.0, 0.0), 0.0) == INFINITY


def test_each_piece_between_breakpoints_takes_its_own_accelerations() -> None:
    """Each piece between two breakpoints has its own constant accelerations.

    Follower 10 m/s accelerating at 2 m/s² to 20 m/s (at 5 s), leader 200 m ahead at 20 m/s
    braking at 1 m/s² (to rest at 20 s): pieces [0, 5], [5, 20], [20, ∞). On [5, 20]:
    s_f = 20 t - 35 and s_l = 190 + 20 t - t² / 2, so gap = 225 - t² / 2, which is 125 m at
    t = sqrt(200) (on [0, 5] the gap, 200 + 10 t - 1.5 t², stays above 200 m).
    """
    f = _leg(-10.0, 10.0, 2.0, 20.0)
    lead = PathLeg("lead", 0.0, ROUTE, 190.0, 20.0, -1.0, 20.0)
    t = crossing_time(f, lead, 0.0, (1.0, 125.0, 0.0), 0.0)
    assert t == pytest.approx(math.sqrt(200.0), abs=1e-9)


def test_starting_on_the_threshold_and_going_inside_is_no_crossing() -> None:
    """Equal speeds, the gap exactly the threshold at t_from, the follower accelerating.

    h = gap - 50 = -t² (then -25 - 10 (t - 5) past the follower's 5 s breakpoint): h is 0 at
    t_from and negative after it, so it never changes sign after t_from: no crossing, also
    not at the breakpoint (h was already inside: zero slope, negative curvature).
    """
    f = _leg(0.0, 10.0, 2.0, 20.0)
    lead = PathLeg("lead", 0.0, ROUTE, 50.0, 10.0, 0.0, 10.0)
    assert crossing_time(f, lead, 0.0, (1.0, 50.0, 0.0), 0.0) == INFINITY
