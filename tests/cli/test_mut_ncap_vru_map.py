"""The NCAP VRU placement on a user map whose lane does not start at x = 0.

``place`` puts the VUT's start at an arc length along its route: the x where it must start
less the x at which the route begins. Every shipped map's eastbound route begins at x = 0,
so here a user map, the straight road with its ``west_east`` route from (20, 8.75) instead
of (0, 8.75), is written to a temporary folder with a copy of the packaged CPFA scenario
that uses it. Known answer, by hand: the road user's path and the lane's y are those of the
straight road, so the closed form is the packaged one (CPFA: y* = 8.75 m, t* = (16.5 − 8.75)
/ (8 / 3.6) = 3.4875 s) and the start's arc length is 20 m less; the runs hit at t* and at
50 % of the width, as on the shipped map (``test_mut_ncap_vru.py``), within 1 ms and 0.2 %.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from coupled_models.scenario_file import load_scenario
from devs_crash_cli.ncap_vru import place, run_vru_matrix, scenario_path, vru_points

ROOT = Path(__file__).resolve().parents[2]
W, L = 1.975, 4.945  # the GV80
X_CROSS, LANE_X0 = 61.5, 20.0
T_STAR = (16.5 - 8.75) / (8.0 / 3.6)


def user_scenario(folder: Path) -> Path:
    """The CPFA scenario on the straight road with its west-east route starting at x = 20 m."""
    text = (ROOT / "maps" / "straight_road.txt").read_text(encoding="utf-8")
    old = "# route.west_east: 0,8.75 120,8.75"
    assert old in text
    text = text.replace(old, "# route.west_east: 20,8.75 120,8.75")
    text = text.replace("# name: straight_road", "# name: user_road")
    (folder / "user_road.txt").write_text(text, encoding="utf-8")
    toml = scenario_path("cpfa", False).read_text(encoding="utf-8")
    assert 'map = "straight_road"' in toml
    toml = toml.replace('map = "straight_road"', f'map = "{(folder / "user_road.txt").as_posix()}"')
    path = folder / "cpfa_user_road.toml"
    path.write_text(toml, encoding="utf-8")
    return path


def test_the_start_is_an_arc_length_from_where_the_lane_begins(tmp_path: Path) -> None:
    """CPFA at 20 km/h: the centre starts at x = 61.5 − 0.25 − L/2 − v t*, arc length x − 20."""
    base = load_scenario(user_scenario(tmp_path))
    grid = base.grid()
    assert grid.route("west_east").pose(0.0)[:2] == (LANE_X0, 8.75)
    got = place({"vut_kmh": 20.0, "vru_kmh": 8.0, "position": 0.5}, base, grid)
    x_start = X_CROSS - 0.5 / 2 - L / 2 - 20.0 / 3.6 * T_STAR
    assert got["t_contact"] == pytest.approx(T_STAR, abs=1e-12)
    assert got["overrides"]["vehicles.vut.start"] == pytest.approx(x_start - LANE_X0, abs=1e-9)


def test_every_point_is_hit_at_the_closed_form_on_the_user_map(tmp_path: Path) -> None:
    """Without AEB, all nine CPFA points: hit at t* within 1 ms, at 50 % within 0.2 %."""
    rows = run_vru_matrix("cpfa", aeb=False, path=user_scenario(tmp_path))
    assert [r["vut_kmh"] for r in rows] == [p["vut_kmh"] for p in vru_points("cpfa")]
    for r in rows:
        assert r["avoided"] is False
        assert r["t_contact"] == pytest.approx(T_STAR, abs=1e-12)
        assert r["t"] == pytest.approx(T_STAR, abs=1e-3)
        assert r["position_got"] == pytest.approx(0.5, abs=2e-3)
        assert r["vut_impact_kmh"] == pytest.approx(r["vut_kmh"], abs=1e-3)
