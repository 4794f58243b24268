"""LegTrack.states over legs that change route, against state_at one instant at a time.

``states`` evaluates each stretch of legs on one route in a single closed-form call; the
oracle is ``state_at`` (each leg's own closed form, one instant at a time), which
``tests/safety/test_safety.py`` checks against ``safety.snapshot``. There, every leg is on one
route; here a vehicle turns onto another route and back, so each stretch must be flushed
with its own times.
"""

from __future__ import annotations

import pytest

from atomic_models.physics import LegTrack, PathLeg
from coupled_models import DEMO_SCENARIO, load_scenario


def _legs() -> list[tuple[float, PathLeg]]:
    """West-east from s = -20 m (two legs: 8 m/s, then braking), south-north, west-east again."""
    grid = load_scenario(DEMO_SCENARIO).grid()
    we, sn = grid.route("west_east"), grid.route("south_north")
    first = PathLeg("car", 0.0, we, -20.0, 8.0, 0.0, 8.0)
    second = PathLeg("car", 1.0, we, first.s_at(1.0), 8.0, -2.0, 8.0)
    third = PathLeg("car", 2.0, sn, -30.0, 5.0, 1.0, 10.0)
    fourth = PathLeg("car", 3.5, we, 10.0, 3.0, 0.0, 3.0)
    return [(0.0, first), (1.0, second), (2.0, third), (3.5, fourth)]


def test_states_over_three_route_changes_agree_with_state_at() -> None:
    """Law: ``states(ts)[k]`` is ``state_at(ts[k])`` for every k, on every stretch."""
    track = LegTrack(_legs())
    ts = [k * 0.25 for k in range(21)]  # 0 .. 5 s: every leg, each with several samples
    x, y, h, v = track.states(ts)
    for k, t in enumerate(ts):
        want = track.state_at(t)
        assert (x[k], y[k], v[k]) == pytest.approx(want[:2] + want[3:], abs=1e-9), t
        assert min(abs(h[k] - want[2]), 360 - abs(h[k] - want[2])) < 1e-9, t


def test_states_are_memoised_for_a_prefix_and_recomputed_for_other_times() -> None:
    """A prefix of the last times is served from the memo; other times are evaluated anew."""
    track = LegTrack(_legs())
    ts = [k * 0.5 for k in range(11)]
    whole = track.states(ts)
    part = track.states(ts[:4])
    for col, full in zip(part, whole, strict=True):
        assert list(col) == list(full[:4])
    shifted = [t + 0.125 for t in ts]
    x, y, _, v = track.states(shifted)
    for k, t in enumerate(shifted):
        want = track.state_at(t)
        assert (x[k], y[k], v[k]) == pytest.approx((want[0], want[1], want[3]), abs=1e-9)
