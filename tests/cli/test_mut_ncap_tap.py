"""The CCFtap matrix of ``devs_crash_cli/ncap_tap.py``: the turn's geometry, overrides, rows, table.

Known answers: the matrix (VUT 10 / 15 / 20 km/h on turn radii 9.00 / 11.75 / 14.75 m, GVT
30 / 45 / 60 km/h) is Euro NCAP's CCFtap (``CCFTAP``'s docstring cites it); the conflict
point is worked out here with Pythagoras on the turn's circle (the module uses acos/sin):
the VUT turns left from (251.75, 250) about a centre R west of its lane, the GVT drives
south in the lane 3.5 m west, at x = 248.25.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from devs_crash_cli import main
from devs_crash_cli.app import UsageProblem
from devs_crash_cli.ncap_tap import (
    CCFTAP,
    ccftap_overrides,
    conflict_point,
    run_ccftap,
    scenario_path,
    tap_lines,
)

NCAP = Path(__file__).resolve().parents[2] / "coupled_models" / "scenarios" / "ncap"


def _by_hand(radius: float) -> tuple[float, float, float]:
    cx = 251.75 - radius
    dx = 248.25 - cx  # from the centre to the GVT's lane
    dy = math.sqrt(radius * radius - dx * dx)
    return 248.25, 250.0 + dy, radius * math.atan2(dy, dx)


@pytest.mark.parametrize("radius", [9.0, 11.75, 14.75])
def test_the_conflict_point_on_the_turn(radius: float) -> None:
    """Known answer: the turn's circle meets x = 248.25 at 250 + √(R² − (R − 3.5)²); arc R·angle."""
    assert conflict_point(radius) == pytest.approx(_by_hand(radius), abs=1e-9)


def test_overrides_of_one_point() -> None:
    """Known answer: both centres reach the conflict point 5 s after the start at their speeds.

    The VUT starts the arc less 5 s of its speed along its turn; the GVT 5 s of its speed north
    of the point. With gap acceptance the VUT also gets the point and its cruise speed.
    """
    x, y, arc = _by_hand(9.0)
    plain = {
        "vehicles.vut.x": 251.75,
        "vehicles.vut.y": 250.0,
        "vehicles.vut.turn_radius": 9.0,
        "vehicles.vut.start": pytest.approx(arc - 10 / 3.6 * 5.0, abs=1e-9),
        "vehicles.vut.speed_kmh": 10.0,
        "vehicles.gvt.x": pytest.approx(x, abs=1e-9),
        "vehicles.gvt.y": pytest.approx(y + 30 / 3.6 * 5.0, abs=1e-9),
        "vehicles.gvt.speed_kmh": 30.0,
    }
    assert ccftap_overrides(10.0, 9.0, 30.0, False) == plain
    assert ccftap_overrides(10.0, 9.0, 30.0, True) == {
        **plain,
        "vehicles.vut.conflict_x": pytest.approx(x, abs=1e-9),
        "vehicles.vut.conflict_y": pytest.approx(y, abs=1e-9),
        "vehicles.vut.cruise_speed_kmh": 10.0,
    }


def test_scenario_paths() -> None:
    """Rule: ``ncap_ccftap.toml`` (keeps its speed) or ``ncap_ccftap_gap.toml`` (gap acceptance)."""
    assert scenario_path(False) == NCAP / "ncap_ccftap.toml"
    assert scenario_path(True) == NCAP / "ncap_ccftap_gap.toml"
    assert scenario_path(True).is_file() and scenario_path(False).is_file()


def test_rows_without_yielding_hit_at_both_speeds() -> None:
    """Known answer: the nine points in matrix order, each hit at the speeds it kept, before 5 s.

    The centres would meet at 5 s; the bodies touch earlier. The times are pinned from the
    simulation (the faster the GVT, the later its front reaches the VUT's side).
    """
    rows = run_ccftap(False)
    assert [(r["vut_kmh"], r["radius"], r["gvt_kmh"]) for r in rows] == [
        (v, radius, g) for v, radius in CCFTAP["vut"] for g in CCFTAP["gvt_kmh"]
    ]
    for r in rows:
        assert set(r) == {
            *("kind", "aeb", "vut_kmh", "radius", "gvt_kmh", "avoided", "t"),
            *("vut_impact_kmh", "gvt_impact_kmh"),
        }
        assert (r["kind"], r["aeb"], r["avoided"]) == ("ccftap", False, False)
        assert r["vut_impact_kmh"] == pytest.approx(r["vut_kmh"], abs=1e-3)
        assert r["gvt_impact_kmh"] == pytest.approx(r["gvt_kmh"], abs=1e-3)
    assert [round(r["t"], 3) for r in rows] == [
        *(4.582, 4.706, 4.773),
        *(4.619, 4.722, 4.781),
        *(4.655, 4.740, 4.792),
    ]


def test_rows_with_gap_acceptance_are_all_avoided() -> None:
    """Rule: an avoided row keeps None for t and both speeds.

    Pinned from the simulation: the driver who yields by gap acceptance (critical gap 4.1 s)
    avoids every point.
    """
    rows = run_ccftap(True)
    assert len(rows) == 9
    for r in rows:
        assert (r["aeb"], r["avoided"], r["t"], r["vut_impact_kmh"], r["gvt_impact_kmh"]) == (
            True,
            True,
            None,
            None,
            None,
        )


def test_the_file_decides_whether_the_driver_yields() -> None:
    """Rule: the gap-acceptance keys follow the file's VUT behaviour, not the ``gap`` flag.

    The yielding file run as ``gap=False`` still yields (rows avoided, marked ``aeb`` False).
    """
    rows = run_ccftap(False, scenario_path(True))
    assert [(r["aeb"], r["avoided"]) for r in rows] == [(False, True)] * 9


def test_a_scenario_without_vut_and_gvt_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Rule: ccftap's --scenario needs vehicles 'vut' and 'gvt': exit 2 naming the file."""
    text = scenario_path(False).read_text(encoding="utf-8")
    path = tmp_path / "mine.toml"
    path.write_text(text.replace("[vehicles.gvt]", "[vehicles.oncoming]"), encoding="utf-8")
    message = f"{path}: an NCAP scenario has vehicles 'vut' and 'gvt'"
    with pytest.raises(UsageProblem) as err:
        run_ccftap(False, path)
    assert str(err.value) == message
    assert main(["ncap", "ccftap", "--scenario", str(path)]) == 2
    out = capsys.readouterr()
    assert (out.out, out.err) == ("", f"devs-crash: error: {message}\n")


def test_tap_lines_whole() -> None:
    """Known answer (the format): header, a hit row, an avoided row."""
    hit = {
        "kind": "ccftap",
        "aeb": False,
        "vut_kmh": 15.0,
        "radius": 11.75,
        "gvt_kmh": 45.0,
        "avoided": False,
        "t": 4.72249,
        "vut_impact_kmh": 14.96,
        "gvt_impact_kmh": 45.04,
    }
    missed = {**hit, "aeb": True, "avoided": True, "t": None}
    missed.update(vut_impact_kmh=None, gvt_impact_kmh=None, radius=9.0, vut_kmh=10.0)
    assert tap_lines([hit, missed]) == [
        "test   yield VUT km/h    R m GVT km/h     t s VUT at impact GVT at impact",
        "ccftap no          15  11.75       45   4.722          15.0          45.0",
        "ccftap gap         10   9.00       45       -       avoided             -",
    ]


def test_the_command_prints_the_table(capsys: pytest.CaptureFixture[str]) -> None:
    """Known answer: ``devs-crash ncap ccftap --aeb``: nine avoided rows under the header."""
    assert main(["ncap", "ccftap", "--aeb"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0] == "test   yield VUT km/h    R m GVT km/h     t s VUT at impact GVT at impact"
    assert lines[1:] == [
        f"ccftap gap   {v:8.0f} {r:6.2f} {g:8.0f}       -       avoided             -"
        for v, r in CCFTAP["vut"]
        for g in CCFTAP["gvt_kmh"]
    ]
