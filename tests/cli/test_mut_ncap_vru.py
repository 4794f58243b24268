"""The NCAP VRU matrices of ``devs_crash_cli/ncap_vru.py``: points, the start placement, rows, table.

Known answers: the protocol's points (VUT 20-60 km/h in 5 km/h steps; CPNA an adult at
5 km/h from the nearside at 25 % and 75 % of the width, CPFA at 8 km/h from the farside at
50 %, CBNA a bicyclist at 15 km/h from the nearside at 50 %), and the placement's closed
form worked by hand from the packaged files: the straight road's west-east lane at
y = 8.75 m from x = 0, the crossing at x = 61.5 m from y = 4.5 (nearside) or 16.5 m
(farside), a GV80 4.945 m long and 1.975 m wide, a pedestrian 0.5 m and a bicycle 0.6 m
wide across their heading.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from coupled_models.scenario_file import load_scenario
from devs_crash_cli import main
from devs_crash_cli.app import UsageProblem
from devs_crash_cli.ncap_vru import (
    VRU_MATRICES,
    VUT_KMH,
    place,
    run_vru_matrix,
    scenario_path,
    vru_points,
    vru_table_lines,
)

NCAP = Path(__file__).resolve().parents[2] / "coupled_models" / "scenarios" / "ncap"
W, L = 1.975, 4.945  # the GV80
Y_LANE, X_CROSS = 8.75, 61.5


def test_the_points_of_each_matrix() -> None:
    """Known answer: positions outside, speeds inside; the road user's speed of each test."""
    assert VUT_KMH == (20, 25, 30, 35, 40, 45, 50, 55, 60)
    assert vru_points("cpna") == [
        {"vut_kmh": float(v), "vru_kmh": 5.0, "position": p}
        for p in (0.25, 0.75)
        for v in range(20, 65, 5)
    ]
    assert vru_points("cpfa") == [
        {"vut_kmh": float(v), "vru_kmh": 8.0, "position": 0.5} for v in range(20, 65, 5)
    ]
    assert vru_points("cbna") == [
        {"vut_kmh": float(v), "vru_kmh": 15.0, "position": 0.5} for v in range(20, 65, 5)
    ]


def _placed(kind: str, point: dict[str, float]) -> dict[str, Any]:
    base = load_scenario(scenario_path(kind, False))
    return place(point, base, base.grid())


def test_placement_nearside_by_hand() -> None:
    """Known answer: CPNA 20 km/h at 25 %: y* = 8.75 − w/2 + 0.25 w, reached after (y* − 4.5)/v_u.

    The VUT's front meets the pedestrian's near face (x = 61.5 − 0.25) when its centre is
    L/2 behind that; it starts v·t* before.
    """
    y_star = Y_LANE - W / 2 + 0.25 * W
    t_star = (y_star - 4.5) / (5.0 / 3.6)
    start = X_CROSS - 0.5 / 2 - L / 2 - 20.0 / 3.6 * t_star
    got = _placed("cpna", {"vut_kmh": 20.0, "vru_kmh": 5.0, "position": 0.25})
    assert got["y_contact"] == pytest.approx(y_star, abs=1e-12)
    assert got["t_contact"] == pytest.approx(t_star, abs=1e-12)
    assert got["overrides"] == {
        "vehicles.vut.speed_kmh": 20.0,
        "vehicles.vut.start": pytest.approx(start, abs=1e-9),
        "road_users.vru.speed_kmh": 5.0,
    }
    assert (y_star, t_star) == pytest.approx((8.25625, 2.7045), abs=1e-9)


def test_placement_farside_by_hand() -> None:
    """Known answer: CPFA walks south from 16.5 m: y* = 8.75 + w/2 − p·w, t* = (16.5 − y*)/v_u.

    At p = 0.3 (off the centre, so that the side's sign shows) and 45 km/h.
    """
    y_star = Y_LANE + W / 2 - 0.3 * W
    t_star = (16.5 - y_star) / (8.0 / 3.6)
    start = X_CROSS - 0.5 / 2 - L / 2 - 45.0 / 3.6 * t_star
    got = _placed("cpfa", {"vut_kmh": 45.0, "vru_kmh": 8.0, "position": 0.3})
    assert got["y_contact"] == pytest.approx(y_star, abs=1e-12)
    assert got["t_contact"] == pytest.approx(t_star, abs=1e-12)
    assert got["overrides"]["vehicles.vut.start"] == pytest.approx(start, abs=1e-9)
    assert got["overrides"]["road_users.vru.speed_kmh"] == 8.0


def test_placement_of_a_bicycle_uses_its_width() -> None:
    """Known answer: CBNA: the bicycle's 0.6 m across its heading sets the near face (61.2 m)."""
    t_star = (Y_LANE - 4.5) / (15.0 / 3.6)
    got = _placed("cbna", {"vut_kmh": 60.0, "vru_kmh": 15.0, "position": 0.5})
    assert got["t_contact"] == pytest.approx(t_star, abs=1e-12)
    assert got["overrides"]["vehicles.vut.start"] == pytest.approx(
        X_CROSS - 0.3 - L / 2 - 60.0 / 3.6 * t_star, abs=1e-9
    )


def test_scenario_paths() -> None:
    """Rule: ``ncap_<kind>.toml`` or ``ncap_<kind>_aeb.toml`` in coupled_models/scenarios/ncap."""
    assert scenario_path("cbna", True) == NCAP / "ncap_cbna_aeb.toml"
    assert scenario_path("cpfa", False) == NCAP / "ncap_cpfa.toml"
    assert all(scenario_path(k, a).is_file() for k in VRU_MATRICES for a in (False, True))


@pytest.mark.parametrize("kind", ["cpfa", "cbna"])
def test_rows_without_aeb_are_the_closed_form(kind: str) -> None:
    """Known answer: without AEB every point is hit at the closed form's time, speed and position.

    Within 1 ms (the detector's step), 1e-3 km/h and 0.2 % of the width.
    """
    rows = run_vru_matrix(kind, aeb=False)
    assert len(rows) == 9
    for r, point in zip(rows, vru_points(kind), strict=True):
        assert set(r) == {
            *point,
            *("kind", "aeb", "avoided", "closed_form_kmh", "t_contact", "t"),
            *("vut_impact_kmh", "position_got"),
        }
        assert {k: r[k] for k in point} == point
        assert (r["kind"], r["aeb"], r["avoided"]) == (kind, False, False)
        assert r["closed_form_kmh"] == point["vut_kmh"]
        assert r["t_contact"] == _placed(kind, point)["t_contact"]
        assert r["t"] == pytest.approx(r["t_contact"], abs=1e-3)
        assert r["vut_impact_kmh"] == pytest.approx(point["vut_kmh"], abs=1e-3)
        assert r["position_got"] == pytest.approx(point["position"], abs=2e-3)


def test_nearside_rows_at_a_quarter_of_the_width() -> None:
    """Known answer: CPNA's 25 % points hit at 25 % from the nearside (the side's sign, + here)."""
    rows = [r for r in run_vru_matrix("cpna", aeb=False) if r["position"] == 0.25]
    assert len(rows) == 9
    for r in rows:
        assert r["position_got"] == pytest.approx(0.25, abs=2e-3)


def test_rows_with_aeb() -> None:
    """Rule: an avoided point has t, speed and position None; the closed form and t_contact stay.

    Pinned from the simulation (the packaged AEB): CPNA at 25 % is avoided up to 35 km/h,
    hit at 40 km/h at 3.210 s and 5.9 km/h, 60.5 % across.
    """
    rows = run_vru_matrix("cpna", aeb=True)
    assert [r["avoided"] for r in rows] == [True] * 4 + [False] * 5 + [True] * 9
    for r in rows[:4]:
        assert (r["t"], r["vut_impact_kmh"], r["position_got"], r["aeb"]) == (None,) * 3 + (True,)
        assert r["closed_form_kmh"] == r["vut_kmh"]
    hit = rows[4]
    assert (hit["t"], hit["vut_impact_kmh"], hit["position_got"]) == pytest.approx(
        (3.209988, 5.8723452, 0.60547696), abs=1e-6
    )


@pytest.mark.parametrize("kind", ["cpna", "cpfa"])
def test_a_late_contact_is_further_along_the_walk(kind: str) -> None:
    """Known answer: braking delays the contact; the road user walks on at its speed meanwhile.

    So a hit row's position (from the side the road user comes from) is the planned one plus
    v_u (t − t_contact) / w: more than planned on either side (CPFA's farside rows measure
    from the north edge). Within 1 % of the width (the VUT's own lateral drift is nil).
    """
    hits = [r for r in run_vru_matrix(kind, aeb=True) if not r["avoided"]]
    assert len(hits) >= 5
    for r in hits:
        walked = r["vru_kmh"] / 3.6 * (r["t"] - r["t_contact"]) / W
        assert walked > 0.05
        assert r["position_got"] == pytest.approx(r["position"] + walked, abs=0.01)


def test_a_scenario_without_vut_and_vru_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Rule: a VRU test's --scenario needs vehicles.vut and road_users.vru: exit 2 naming the file."""
    text = scenario_path("cbna", False).read_text(encoding="utf-8")
    path = tmp_path / "mine.toml"
    path.write_text(text.replace("[road_users.vru]", "[road_users.bike]"), encoding="utf-8")
    message = f"{path}: an NCAP VRU scenario has vehicles.vut and road_users.vru"
    with pytest.raises(UsageProblem) as err:
        run_vru_matrix("cbna", False, path)
    assert str(err.value) == message
    assert main(["ncap", "cbna", "--scenario", str(path)]) == 2
    out = capsys.readouterr()
    assert (out.out, out.err) == ("", f"devs-crash: error: {message}\n")


def test_table_lines_whole() -> None:
    """Known answer (the format): header, a hit row, an avoided row, as ``devs-crash ncap`` prints them."""
    hit = {
        "kind": "cpna",
        "aeb": True,
        "vut_kmh": 40.0,
        "vru_kmh": 5.0,
        "position": 0.25,
        "avoided": False,
        "t": 3.209988,
        "vut_impact_kmh": 5.8723,
        "position_got": 0.605477,
        "closed_form_kmh": 40.0,
    }
    missed = {**hit, "aeb": False, "avoided": True, "t": None, "vut_impact_kmh": None}
    missed.update(position_got=None, position=0.75, vut_kmh=20.0, closed_form_kmh=20.0)
    assert vru_table_lines([hit, missed]) == [
        "test  AEB VUT km/h VRU km/h pos %     t s VUT at impact at pos % closed form",
        "cpna  on        40        5    25   3.210           5.9     60.5        40.0",
        "cpna  off       20        5    75       -       avoided        -        20.0",
    ]


CBNA_TABLE = [
    "test  AEB VUT km/h VRU km/h pos %     t s VUT at impact at pos % closed form",
    "cbna  off       20       15    50   1.020          20.0     49.9        20.0",
    "cbna  off       25       15    50   1.020          25.0     49.9        25.0",
    "cbna  off       30       15    50   1.020          30.0     50.0        30.0",
    "cbna  off       35       15    50   1.020          35.0     50.0        35.0",
    "cbna  off       40       15    50   1.020          40.0     49.9        40.0",
    "cbna  off       45       15    50   1.020          45.0     50.0        45.0",
    "cbna  off       50       15    50   1.020          50.0     50.0        50.0",
    "cbna  off       55       15    50   1.020          55.0     50.0        55.0",
    "cbna  off       60       15    50   1.020          60.0     50.0        60.0",
]


def test_the_command_prints_the_table(capsys: pytest.CaptureFixture[str]) -> None:
    """Known answer: ``devs-crash ncap cbna`` whole (t = 4.25 m / (15 km/h) = 1.020 s, the closed form)."""
    assert main(["ncap", "cbna"]) == 0
    assert capsys.readouterr().out.splitlines() == CBNA_TABLE
