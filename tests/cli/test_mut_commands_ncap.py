"""The car-to-car NCAP matrices of ``devs_crash_cli/commands_ncap.py``: points, closed form, rows, table.

Known answers: the matrices are the Euro NCAP AEB Car-to-Car protocol v3.0.2's (CCRs
10-50 km/h onto a standing GVT, CCRm 30-80 km/h onto one at 20 km/h, both from a TTC of
4 s; CCRb 50/50 km/h at 12 or 40 m with the GVT braking at 2 or 6 m/s²). The CCRb
closing speeds are the reference table's (``shared/reference/euroncap_ccrb_analytic_no_aeb.csv``,
rounded to 0.1 km/h), its impact times worked out below from the kinematics.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import pytest

from devs_crash_cli import main
from devs_crash_cli.app import UsageProblem
from devs_crash_cli.commands_ncap import (
    MATRICES,
    closed_form_closing_kmh,
    matrix_points,
    run_matrix,
    scenario_path,
    table_lines,
)

NCAP = Path(__file__).resolve().parents[2] / "coupled_models" / "scenarios" / "ncap"

# the CCRb reference: (headway m, GVT deceleration m/s²) → closing speed at impact (km/h)
CCRB_CLOSING = {(12.0, 2.0): 24.9, (12.0, 6.0): 43.2, (40.0, 2.0): 45.5, (40.0, 6.0): 50.0}


def _ccrb_time(h: float, d: float) -> float:
    """Impact time of CCRb without AEB: √(2h/d) while the GVT brakes, else after it stopped.

    At the common speed v the gap shrinks by d t²/2; the GVT stops at v/d after v²/(2d) m,
    and the VUT then needs (h + v²/(2d)) / v in all.
    """
    v = 50 / 3.6
    t = math.sqrt(2 * h / d)
    return t if t < v / d else (h + v * v / (2 * d)) / v


def test_the_points_of_each_matrix() -> None:
    """Known answer: CCRs / CCRm start 4 s of TTC apart (headway = closing speed × 4 s); CCRb's four cases."""
    assert matrix_points("ccrs") == [
        {"vut_kmh": float(v), "gvt_kmh": 0.0, "headway": v / 3.6 * 4.0, "decel": 0.0}
        for v in range(10, 55, 5)
    ]
    assert matrix_points("ccrm") == [
        {"vut_kmh": float(v), "gvt_kmh": 20.0, "headway": (v - 20.0) / 3.6 * 4.0, "decel": 0.0}
        for v in range(30, 85, 5)
    ]
    assert matrix_points("ccrb") == [
        {"vut_kmh": 50.0, "gvt_kmh": 50.0, "headway": h, "decel": d}
        for h, d in ((12.0, 2.0), (12.0, 6.0), (40.0, 2.0), (40.0, 6.0))
    ]
    assert [p["vut_kmh"] for p in matrix_points("ccrs")][::4] == [10.0, 30.0, 50.0]
    assert set(MATRICES) == {"ccrs", "ccrm", "ccrb"}


def test_closed_form_closing_speeds() -> None:
    """Known answer: constant speeds keep the initial closing speed; CCRb's against the reference table."""
    assert closed_form_closing_kmh(
        {"vut_kmh": 50.0, "gvt_kmh": 20.0, "headway": 33.3, "decel": 0.0}
    ) == pytest.approx(30.0, abs=1e-12)
    for (h, d), closing in CCRB_CLOSING.items():
        point = {"vut_kmh": 50.0, "gvt_kmh": 50.0, "headway": h, "decel": d}
        assert closed_form_closing_kmh(point) == pytest.approx(closing, abs=0.05)
    # hit while braking: d·√(2h/d) exactly (12 m at 6 m/s²: t = 2 s, 12 m/s)
    assert closed_form_closing_kmh(
        {"vut_kmh": 50.0, "gvt_kmh": 50.0, "headway": 12.0, "decel": 6.0}
    ) == pytest.approx(12.0 * 3.6, rel=1e-12)
    # the GVT stopped first: the VUT's whole speed (a 60 km/h VUT, 40 m, 6 m/s²)
    assert closed_form_closing_kmh(
        {"vut_kmh": 60.0, "gvt_kmh": 50.0, "headway": 40.0, "decel": 6.0}
    ) == pytest.approx(60.0, rel=1e-12)


def test_scenario_paths_are_the_packaged_files() -> None:
    """Rule: ``ncap_<kind>.toml``, with ``_aeb`` for the AEB VUT, in coupled_models/scenarios/ncap."""
    assert scenario_path("ccrb", False) == NCAP / "ncap_ccrb.toml"
    assert scenario_path("ccrm", True) == NCAP / "ncap_ccrm_aeb.toml"
    assert all(scenario_path(k, a).is_file() for k in MATRICES for a in (False, True))


def test_ccrb_rows_without_aeb_are_the_closed_form() -> None:
    """Known answer: every CCRb row whole; times and closing speeds from the kinematics (above).

    The VUT keeps its 50 km/h (its speed at impact); the closing speed is the reference table's.
    """
    rows = run_matrix("ccrb", aeb=False)
    assert [sorted(r) for r in rows] == [
        sorted(
            [
                "vut_kmh",
                "gvt_kmh",
                "headway",
                "decel",
                "kind",
                "aeb",
                "avoided",
                "closed_form_kmh",
                "t",
                "vut_impact_kmh",
                "closing_kmh",
            ]
        )
    ] * 4
    for r, point in zip(rows, matrix_points("ccrb"), strict=True):
        h, d = point["headway"], point["decel"]
        assert {k: r[k] for k in point} == point
        assert (r["kind"], r["aeb"], r["avoided"]) == ("ccrb", False, False)
        assert r["t"] == pytest.approx(_ccrb_time(h, d), abs=2e-3)
        assert r["vut_impact_kmh"] == pytest.approx(50.0, abs=1e-3)
        assert r["closing_kmh"] == pytest.approx(CCRB_CLOSING[(h, d)], abs=0.1)
        assert r["closed_form_kmh"] == closed_form_closing_kmh(point)


def test_ccrs_rows_hit_at_the_start_ttc() -> None:
    """Known answer: CCRs without AEB hits at t = 4 s (the start TTC) at the VUT's whole speed."""
    rows = run_matrix("ccrs", aeb=False, engine="reference")
    assert len(rows) == 9
    for r in rows:
        assert r["t"] == pytest.approx(4.0, abs=2e-3)
        assert r["vut_impact_kmh"] == pytest.approx(r["vut_kmh"], abs=1e-3)
        assert r["closing_kmh"] == pytest.approx(r["vut_kmh"], abs=1e-3)


def test_ccrb_with_aeb_avoids_three_of_four() -> None:
    """Rule: an avoided point has t, VUT speed and closing speed None; the closed form stays.

    Pinned from the simulation (the packaged AEB's TTC stages): only 12 m / 6 m/s² is hit,
    at 2.574 s and 10.8 km/h (``tests/scenario/test_ncap_aeb_oracle.py`` checks such rows
    against a kinematic oracle).
    """
    rows = run_matrix("ccrb", aeb=True)
    assert [r["avoided"] for r in rows] == [True, False, True, True]
    for r in (rows[0], rows[2], rows[3]):
        assert (r["t"], r["vut_impact_kmh"], r["closing_kmh"], r["aeb"]) == (None, None, None, True)
        assert r["closed_form_kmh"] == closed_form_closing_kmh(r)
    hit = rows[1]
    assert hit["t"] == pytest.approx(2.574, abs=1e-3)
    assert hit["vut_impact_kmh"] == pytest.approx(10.8, abs=0.05)
    assert hit["closing_kmh"] == pytest.approx(10.8, abs=0.05)


def _scenario_with(tmp_path: Path, ids: tuple[str, str]) -> Path:
    text = (NCAP / "ncap_ccrs.toml").read_text(encoding="utf-8")
    text = text.replace("[vehicles.gvt]", f"[vehicles.{ids[0]}]").replace(
        "[vehicles.vut]", f"[vehicles.{ids[1]}]"
    )
    path = tmp_path / "mine.toml"
    path.write_text(text, encoding="utf-8")
    return path


def test_a_scenario_without_vut_and_gvt_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Rule: --scenario needs vehicles 'vut' and 'gvt': exit 2 naming the file, no table."""
    path = _scenario_with(tmp_path, ("lead", "vut"))
    with pytest.raises(UsageProblem) as err:
        run_matrix("ccrs", False, path)
    assert str(err.value) == f"{path}: an NCAP scenario has vehicles 'vut' and 'gvt'"
    assert main(["ncap", "ccrs", "--scenario", str(path)]) == 2
    out = capsys.readouterr()
    assert out.out == ""
    assert out.err == f"devs-crash: error: {path}: an NCAP scenario has vehicles 'vut' and 'gvt'\n"


def test_an_own_scenario_moves_the_points_from_its_gvt(tmp_path: Path) -> None:
    """Rule: the VUT starts gvt.start − (L_vut + L_gvt)/2 − headway: moving the GVT moves both.

    The GVT 30 m further on: the same CCRs rows (t = 4 s), the file's other settings kept.
    """
    text = (NCAP / "ncap_ccrs.toml").read_text(encoding="utf-8")
    assert "start = 100.0" in text
    path = tmp_path / "far.toml"
    path.write_text(text.replace("start = 100.0", "start = 130.0"), encoding="utf-8")
    for r in run_matrix("ccrs", False, path):
        assert r["t"] == pytest.approx(4.0, abs=2e-3)


def _row(**over: Any) -> dict[str, Any]:
    row: dict[str, Any] = {
        "kind": "ccrb",
        "aeb": True,
        "vut_kmh": 50.0,
        "gvt_kmh": 50.0,
        "headway": 12.0,
        "decel": 6.0,
        "avoided": False,
        "t": 2.5744,
        "vut_impact_kmh": 10.84,
        "closing_kmh": 10.76,
        "closed_form_kmh": 43.2,
    }
    row.update(over)
    return row


def test_table_lines_whole() -> None:
    """Known answer (the format): header, a hit row, an avoided row, as ``devs-crash ncap`` prints them."""
    rows = [
        _row(),
        _row(aeb=False, kind="ccrs", vut_kmh=10.0, gvt_kmh=0.0, headway=11.11, decel=0.0),
        _row(avoided=True, t=None, vut_impact_kmh=None, closing_kmh=None, headway=40.0),
    ]
    assert table_lines(rows) == [
        "test  AEB VUT km/h GVT km/h  gap m GVT b     t s VUT at impact  closing closed form",
        "ccrb  on        50       50   12.0     6   2.574          10.8     10.8        43.2",
        "ccrs  off       10        0   11.1     0   2.574          10.8     10.8        43.2",
        "ccrb  on        50       50   40.0     6       -       avoided        -        43.2",
    ]
    assert table_lines([]) == [table_lines(rows)[0]]  # no rows: the header alone


CCRB_AEB_TABLE = [
    "test  AEB VUT km/h GVT km/h  gap m GVT b     t s VUT at impact  closing closed form",
    "ccrb  on        50       50   12.0     2       -       avoided        -        24.9",
    "ccrb  on        50       50   12.0     6   2.574          10.8     10.8        43.2",
    "ccrb  on        50       50   40.0     2       -       avoided        -        45.5",
    "ccrb  on        50       50   40.0     6       -       avoided        -        50.0",
]


def test_the_command_prints_the_table(capsys: pytest.CaptureFixture[str]) -> None:
    """Known answer: ``devs-crash ncap ccrb --aeb`` prints the table whole (rows as pinned above)."""
    assert main(["ncap", "ccrb", "--aeb"]) == 0
    assert capsys.readouterr().out.splitlines() == CCRB_AEB_TABLE


def test_the_command_as_json(capsys: pytest.CaptureFixture[str]) -> None:
    """Rule: --json prints the rows, keys sorted, the same rows ``run_matrix`` returns."""
    assert main(["ncap", "ccrb", "--json"]) == 0
    out = capsys.readouterr().out
    assert json.loads(out) == json.loads(json.dumps(run_matrix("ccrb", False)))
    assert out == json.dumps(json.loads(out), sort_keys=True, indent=1) + "\n"


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (
            ["ncap", "ccrx"],
            "ncap: unknown test 'ccrx' (known: ccrs, ccrm, ccrb, cpna, cpfa, cbna, ccftap)",
        ),
        (
            ["ncap", "ccrs", "ccrm", "--scenario", "x.toml"],
            "ncap: --scenario goes with exactly one test",
        ),
    ],
)
def test_bad_tests_exit_2(
    args: list[str], message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    """Rule: an unknown test or --scenario with two tests: exit 2 and the one message, nothing run."""
    assert main(args) == 2
    out = capsys.readouterr()
    assert (out.out, out.err) == ("", f"devs-crash: error: {message}\n")
