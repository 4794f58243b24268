"""PathLeg: its JSON whole, time_at past the speed limit, and the bisection fallback's answer.

Answers by hand from constant-acceleration kinematics: from v0 at a to v_limit takes
(v_limit - v0) / a and covers (v_limit² - v0²) / (2 a); beyond it the leg runs at v_limit.
``time_at``'s docstring: the smallest float t >= t0 with s_at(t) >= s.
"""

from __future__ import annotations

import math

import pytest

from atomic_models.physics import PathLeg
from coupled_models import DEMO_SCENARIO, load_scenario

ROUTE = load_scenario(DEMO_SCENARIO).grid().route("west_east")


def test_a_path_leg_as_json_whole() -> None:
    """Every key of the schedule's path leg, the route by its label."""
    leg = PathLeg("car", 1.5, ROUTE, -20.0, 8.0, -2.0, 12.0)
    assert leg.to_dict() == {
        "leg": "path",
        "vehicle": "car",
        "t0": 1.5,
        "route": ROUTE.label,
        "s0": -20.0,
        "v0": 8.0,
        "a": -2.0,
        "v_limit": 12.0,
    }


def test_time_at_past_the_speed_limit() -> None:
    """10 m/s at 2 m/s² to 20 m/s: the limit at 5 s after 75 m; 100 m more take 5 s at 20 m/s."""
    leg = PathLeg("car", 0.0, ROUTE, 0.0, 10.0, 2.0, 20.0)
    assert leg.t_limit == 5.0
    assert leg.time_at(75.0) == pytest.approx(5.0, abs=1e-12)
    assert leg.time_at(175.0) == pytest.approx(10.0, abs=1e-12)
    t = leg.time_at(175.0)
    assert leg.s_at(t) >= 175.0 > leg.s_at(math.nextafter(t, 0.0))


@pytest.mark.parametrize(
    ("v0", "a", "v_limit", "s"),
    [
        (1.0, 0.0, 1.0, 2.0),
        (10.0, 2.0, 20.0, 175.0),
        (10.0, -2.0, 10.0, 20.0),
        (3.0, 0.5, 4.0, 0.1),
    ],
)
def test_the_bisection_fallback_finds_what_time_at_finds(
    v0: float, a: float, v_limit: float, s: float
) -> None:
    """Law: ``_bisect_time``, time_at's fallback, returns what time_at returns.

    That is the smallest float t with s_at(t) >= s; at 1 m/s from 0, s = 2 m is reached
    exactly at t = 2.0, which is that float.
    """
    leg = PathLeg("car", 0.0, ROUTE, 0.0, v0, a, v_limit)
    assert leg._bisect_time(s, 1.0) == leg.time_at(s)
    if (v0, a) == (1.0, 0.0):
        assert leg._bisect_time(s, 1.0) == 2.0
