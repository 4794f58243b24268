"""The run's safety record over whole runs: its defaults, which pairs it measures and over which window (issue 18).

Oracle, worked by hand (SUMO's following measures, as ``ssm`` documents them, and as
``test_mut_pair.py`` checks them for one pair): on the demo map's ``west_east`` route
(y = 48.75 m, heading east, x = the arc length) A drives at 20 m/s from x = 0 and B at
10 m/s from x = 44, 4 m × 2 m cars. The gap is 40 − 10 t m and Δv = 10 m/s, so TTC(t) =
4 − t s and DRAC(t) = 5 / (4 − t) m/s². Before an impact the extremes are the last sample's:
on the record's 0.1 s grid over [0, T) that is T − 0.1. The record rounds to 4 decimals,
series times to 6. Which pairs are measured: those whose sampled centres come within
``RANGE`` = 50 m less the margin (vmax_a + vmax_b) · 0.1 s (``_pairs_in_range``), each
over [the later start (never before 0), the earlier of ``until``, a collision and a sink's
end), none if that window is empty.
"""

from __future__ import annotations

import json

import pytest

from atomic_models.physics import PathLeg
from atomic_models.safety.pair import Thresholds
from atomic_models.safety.report import RANGE, safety_record
from coupled_models import DEMO_SCENARIO, load_scenario

CAR = (4.0, 2.0)
GRID = load_scenario(DEMO_SCENARIO).grid()
WE, SN = GRID.route("west_east"), GRID.route("south_north")


def car(vid: str, s0: float, v: float, t0: float = 0.0, route: str = "we") -> list:
    """One constant-speed leg from ``t0`` at arc length ``s0`` (m) on the route."""
    path = WE if route == "we" else SN
    return [(t0, PathLeg(vid, t0, path, s0, v, 0.0, v))]


def follow(t0: float = 0.0) -> dict[str, list]:
    """The oracle's pair, each leg started at ``t0`` where it is on the closed form's line."""
    return {"a": car("a", 20.0 * t0, 20.0, t0), "b": car("b", 44.0 + 10.0 * t0, 10.0, t0)}


def dims(*ids: str) -> dict[str, tuple[float, float]]:
    return {v: CAR for v in ids}


def pairs_of(record: dict) -> list[list[str]]:
    return [p["vehicles"] for p in record["pairs"]]


def test_a_direct_call_with_the_defaults_is_the_hand_worked_record() -> None:
    """Defaults: series every 0.1 s (``sample_interval`` 0 means ``SUMMARY_STEP``), series on.

    Over [0, 3): TTC least 1.1 s and DRAC largest 5 / 1.1 = 4.545454… → 4.5455 (4 decimals),
    both at 2.9 s; TTC < 3 s from just after 1 s, DRAC > 3 m/s² from just after 4 − 5/3 s
    (both bisected to 1e-4 s); same lane: no PET. The series: t = 0, 0.1, …, 2.9 (30
    samples), TTC 4 − t and DRAC 5 / (4 − t) at each, rounded to 4 decimals.
    """
    r = safety_record(follow(), dims("a", "b"), [], 3.0)
    assert r["thresholds"] == {"ttc": 3.0, "pet": 2.0, "drac": 3.0}
    assert (r["sample_interval"], r["range"]) == (0.1, RANGE)
    assert (r["ttc_min"], r["ttc_min_t"], r["drac_max"], r["drac_max_t"]) == (1.1, 2.9, 4.5455, 2.9)
    assert (r["pet_min"], r["pet_min_t"], r["pet_first_t"], r["predicted_t"]) == (None,) * 4
    assert 1.0 < r["ttc_first_t"] <= 1.0001 and r["first_warning_t"] == r["ttc_first_t"]
    assert 4 - 5 / 3 - 1e-4 < r["drac_first_t"] <= 4 - 5 / 3 + 1e-4
    (p,) = r["pairs"]
    assert p["vehicles"] == ["a", "b"] and p["kind"] == "following"
    series = p["series"]
    ts = [round(k / 10, 6) for k in range(30)]
    assert series["t"] == ts
    assert series["kind"] == ["following"] * 30
    assert series["ttc"] == [round(4 - t, 4) for t in ts]
    assert series["drac"] == [round(5 / (4 - t), 4) for t in ts]


def test_series_times_are_rounded_to_the_microsecond_and_values_to_4_decimals() -> None:
    """A 0.1234567 s series step: times to 6 decimals, values to 4.

    t = k · 0.1234567 is written 0.123457, 0.246913, …; TTC = 4 − t is 3.8765 at the second
    sample.
    """
    r = safety_record(follow(), dims("a", "b"), [], 1.0, sample_interval=0.1234567)
    series = r["pairs"][0]["series"]
    assert series["t"] == [round(k * 0.1234567, 6) for k in range(9)]
    assert series["t"][1:3] == [0.123457, 0.246913]
    assert series["ttc"][1] == 3.8765


def test_without_series_no_pair_has_one() -> None:
    """``series=False`` (sweeps): the summary is the same, no pair carries a series."""
    full = safety_record(follow(), dims("a", "b"), [], 3.0)
    bare = safety_record(follow(), dims("a", "b"), [], 3.0, series=False)
    assert "series" not in bare["pairs"][0]
    del full["pairs"][0]["series"]
    assert json.dumps(bare, sort_keys=True) == json.dumps(full, sort_keys=True)


def test_the_thresholds_given_are_the_ones_measured_against() -> None:
    """TTC < 2 s from just after t = 2; DRAC = 5 / (4 − t) > 4 m/s² from just after t = 2.75."""
    th = Thresholds(ttc=2.0, pet=1.0, drac=4.0)
    r = safety_record(follow(), dims("a", "b"), [], 3.0, thresholds=th)
    assert r["thresholds"] == {"ttc": 2.0, "pet": 1.0, "drac": 4.0}
    assert 2.0 < r["ttc_first_t"] <= 2.0001
    assert 2.75 < r["drac_first_t"] <= 2.7501
    assert r["pairs"][0]["ttc_first_t"] == r["ttc_first_t"]


@pytest.mark.parametrize("leaves", ["a", "b"])
def test_a_pair_is_measured_until_either_vehicle_leaves(leaves: str) -> None:
    """A sink takes one of them off at 2 s: the window is [0, 2).

    Its last sample is 1.9 s, where TTC = 2.1 s and DRAC = 5 / 2.1 = 2.38095… → 2.381 (4
    decimals); 20 series samples.
    """
    r = safety_record(follow(), dims("a", "b"), [], 3.0, ends={leaves: 2.0})
    (p,) = r["pairs"]
    assert (p["ttc_min"], p["ttc_min_t"], p["drac_max"], p["drac_max_t"]) == (2.1, 1.9, 2.381, 1.9)
    assert p["series"]["t"] == [round(k / 10, 6) for k in range(20)]
    assert p["drac_first_t"] is None  # DRAC > 3 only from t > 2.33 s, after B or A left


def test_a_sink_end_after_the_run_changes_nothing() -> None:
    """Ends later than ``until`` leave the window [0, until)."""
    plain = safety_record(follow(), dims("a", "b"), [], 3.0)
    late = safety_record(follow(), dims("a", "b"), [], 3.0, ends={"a": 5.0, "b": 7.5})
    assert late == plain


@pytest.mark.parametrize("late", ["a", "b"])
def test_a_pair_is_measured_from_the_later_start(late: str) -> None:
    """One vehicle's first leg starts at 1 s (on the same lines): the window is [1, 3).

    So the series starts at t = 1.0 (20 samples), and TTC = 4 − t is 3 there, not yet < 3.
    """
    legs = follow()
    legs[late] = follow(1.0)[late]
    r = safety_record(legs, dims("a", "b"), [], 3.0)
    (p,) = r["pairs"]
    assert p["series"]["t"] == [round(1 + k / 10, 6) for k in range(20)]
    assert p["series"]["ttc"][0] == 3.0
    assert (p["ttc_min"], p["ttc_min_t"]) == (1.1, 2.9)


def test_vehicles_on_the_road_before_the_run_are_measured_from_0() -> None:
    """Both legs start at −1 s (A at x = −20, B at x = 34): the window is still [0, 3).

    On the same lines, so the record is exactly the one of the pair started at 0.
    """
    legs = follow(-1.0)
    r = safety_record(legs, dims("a", "b"), [], 3.0)
    assert r["pairs"][0]["series"]["t"][0] == 0.0
    assert r == safety_record(follow(), dims("a", "b"), [], 3.0)


def test_a_vehicle_starting_at_the_end_is_in_no_pair_and_the_others_still_are() -> None:
    """A pair with an empty window is skipped, and the next pair is still measured.

    ``b`` is parked at x = 30 and its leg starts at ``until`` = 3 s: an empty window [3, 3)
    with each of the others, not measured. The oracle's pair as ``a`` and ``c`` is measured
    (the pair after a skipped one is not skipped too).
    """
    legs = {
        "a": car("a", 0.0, 20.0),
        "b": car("b", 30.0, 0.0, t0=3.0),
        "c": car("c", 44.0, 10.0),
    }
    r = safety_record(legs, dims("a", "b", "c"), [], 3.0)
    assert pairs_of(r) == [["a", "c"]]
    assert (r["ttc_min"], r["ttc_min_t"]) == (1.1, 2.9)


def test_a_pair_close_only_in_the_first_second_is_measured() -> None:
    """The range test samples from t = 0: a pair in range only at the start is measured.

    ``a`` parked at x = 0, ``b`` from x = 40 driving away east at 20 m/s, ``c`` parked 1 km
    south. At t = 0 the centres of a and b are 40 m apart (margin 2 m: in range); from t = 1 s
    on they are at least 60 m apart. Only (a, b) is within range.
    """
    legs = {
        "a": car("a", 0.0, 0.0),
        "b": car("b", 40.0, 20.0),
        "c": car("c", -1000.0, 0.0, route="sn"),
    }
    r = safety_record(legs, dims("a", "b", "c"), [], 2.0)
    assert pairs_of(r) == [["a", "b"]]


def test_the_last_pair_alone_in_range_is_measured() -> None:
    """The last pair in sorted order, alone in range, is measured.

    ``a`` parked 1 km south, ``b`` and ``c`` parked 20 m apart on ``west_east``: (b, c) is the
    only pair in range (c follows b, one lane, heading alike, but neither moves: no TTC).
    """
    legs = {
        "a": car("a", -1000.0, 0.0, route="sn"),
        "b": car("b", 0.0, 0.0),
        "c": car("c", 20.0, 0.0),
    }
    r = safety_record(legs, dims("a", "b", "c"), [], 2.0)
    assert pairs_of(r) == [["b", "c"]]
    assert r["pairs"][0]["kind"] == "following" and r["ttc_min"] is None


@pytest.mark.parametrize(("gap", "measured"), [(52.0, True), (52.5, False)])
def test_the_range_test_with_its_margin_from_both_sides(gap: float, measured: bool) -> None:
    """In range iff the least sampled distance less the margin is <= ``RANGE``.

    ``a`` parked at x = 0, ``b`` from x = gap driving away at 20 m/s (so the closest sample is
    t = 0, at ``gap``), ``c`` parked 1 km south. The margin is (0 + 20) · 0.1 = 2 m, so (a, b)
    is in range iff gap − 2 <= 50: at 52 m exactly on the edge (in), at 52.5 m out.
    """
    legs = {
        "a": car("a", 0.0, 0.0),
        "b": car("b", gap, 20.0),
        "c": car("c", -1000.0, 0.0, route="sn"),
    }
    r = safety_record(legs, dims("a", "b", "c"), [], 2.0)
    assert pairs_of(r) == ([["a", "b"]] if measured else [])


def test_the_record_has_no_pair_to_report_when_nothing_is_in_range() -> None:
    """Nothing measured: every summary value is None and the thresholds still written."""
    legs = {
        "a": car("a", 0.0, 0.0),
        "b": car("b", 80.0, 0.0),
        "c": car("c", -1000.0, 0.0, route="sn"),
    }
    r = safety_record(legs, dims("a", "b", "c"), [], 2.0)
    assert r["pairs"] == [] and r["first_warning_t"] is None
    assert all(r[k] is None for k in ("ttc_min", "drac_max", "pet_min", "predicted_t"))
    assert r["thresholds"] == {"ttc": 3.0, "pet": 2.0, "drac": 3.0}
