"""The ``paper`` command's table and figure (``devs_crash_cli/commands_paper.py``).

Known answers: the statuses are the paper's Tables 5 and 6 (``coupled_models/paper.py``
holds them; one collision in each table, Table 5 row 4 and Table 6 row 5); the times, gaps
and crash points are the simulation's as ``tests/scenario/test_paper.py`` pins them. The
table's format is the one ``table_lines`` documents.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

import animation.plots
from coupled_models import run_scenario
from coupled_models.paper import row_scenario
from devs_crash_cli import main
from devs_crash_cli.commands_paper import _plot_gap, _yes_no, table_lines

HEADER = (
    "table row  GV80 km/h a m/s2  Morning km/h a m/s2  paper  ours      t s min gap m  crash points"
)
TABLE_5 = [
    HEADER,
    "    5   1         60   0.00            60   0.00  False False        -    22.945  -",
    "    5   2         60   1.00            60   0.00  False False        -    63.800  -",
    "    5   3         60   0.10            60   0.00  False False        -     8.444  -",
    "    5   4         60   0.20            60   0.00   True  True   19.558     0.002  "
    "gv80 2 TOP_RIGHT, morning 11 LEFT_FRONT",
    "    5   5         60   0.00            60   1.00  False False        -   115.400  -",
    "all 5 rows match the paper",
]


def _row(**over: Any) -> dict[str, Any]:
    row: dict[str, Any] = {
        "table": 6,
        "row": 5,
        "inputs": {
            "gv80_speed_kmh": 60.0,
            "gv80_acceleration": 0.0,
            "morning_speed_kmh": 0.0,
            "morning_acceleration": 0.8,
        },
        "paper_status": True,
        "status": True,
        "match": True,
        "collision_t": 4.4994,
        "crash_points": {
            "gv80": {"point": 12, "point_name": "FRONT"},
            "morning": {"point": 10, "point_name": "TOP_LEFT"},
        },
        "min_gap": 0.0012,
    }
    row.update(over)
    return row


def test_yes_no() -> None:
    """Rule: the paper's status words are Python's, ``True`` / ``False``."""
    assert (_yes_no(True), _yes_no(False)) == ("True", "False")


def test_table_lines_whole() -> None:
    """Known answer (the format): a collision row with its crash points, a miss, a mismatch."""
    miss = _row(
        row=1,
        paper_status=False,
        status=False,
        collision_t=None,
        crash_points=None,
        min_gap=45.1,
    )
    miss["inputs"] = {**miss["inputs"], "morning_speed_kmh": 60.0, "morning_acceleration": 0.1}
    wrong = _row(row=2, status=False, match=False, collision_t=None, crash_points={})
    assert table_lines([_row(), miss, wrong]) == [
        HEADER,
        "    6   5         60   0.00             0   0.80   True  True    4.499     0.001  "
        "gv80 12 FRONT, morning 10 TOP_LEFT",
        "    6   1         60   0.00            60   0.10  False False        -    45.100  -",
        "    6   2         60   0.00             0   0.80   True False        -     0.001  -"
        "  MISMATCH",
    ]


def test_the_command_prints_table_5(capsys: pytest.CaptureFixture[str]) -> None:
    """Known answer: ``devs-crash paper --table 5`` whole; every status the paper's; exit 0."""
    assert main(["paper", "--table", "5"]) == 0
    assert capsys.readouterr().out.splitlines() == TABLE_5


def test_the_gap_figure_shows_the_hit_and_the_closest_miss(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Rule (Fig. 7c/d): the first collision row and the miss with the smallest gap.

    Ties go to the lower row; each is run again on the engine and detector asked; the real
    figure is written.

    The rows' gaps are made up here so that two misses tie (rows 1 and 2 at 1.0 m, row 3
    further); rows 4 and 5 both count as hits, row 4 is the first.
    """
    drawn: list[tuple[str, dict[str, Any]]] = []
    real = animation.plots.plot_gap

    def recording(runs: list[tuple[str, dict[str, Any]]], out: Path) -> Path:
        drawn.extend(runs)
        return real(runs, out)

    monkeypatch.setattr(animation.plots, "plot_gap", recording)
    rows = [
        {"row": 3, "paper_status": False, "min_gap": 0.5 + 0.5 * 1.5},
        {"row": 2, "paper_status": False, "min_gap": 1.0},
        {"row": 4, "paper_status": True, "min_gap": 0.0},
        {"row": 1, "paper_status": False, "min_gap": 1.0},
        {"row": 5, "paper_status": True, "min_gap": 0.0},
    ]
    out = tmp_path / "gap.png"
    _plot_gap(5, rows, "reference", "paper", out)
    assert [label for label, _ in drawn] == ["Table 5 row 4", "Table 5 row 1"]
    for (_, run), row in zip(drawn, (4, 1), strict=True):
        assert run == run_scenario(row_scenario(5, row, "paper"), engine="reference")
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_gap_figure_without_a_hit(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Rule: a table without a collision row draws its closest miss alone."""
    drawn: list[str] = []
    real = animation.plots.plot_gap

    def recording(runs: list[tuple[str, dict[str, Any]]], out: Path) -> Path:
        drawn.extend(label for label, _ in runs)
        return real(runs, out)

    monkeypatch.setattr(animation.plots, "plot_gap", recording)
    rows = [
        {"row": 2, "paper_status": False, "min_gap": 3.0},
        {"row": 3, "paper_status": False, "min_gap": 2.0},
    ]
    _plot_gap(6, rows, "simpy", None, tmp_path / "g.png")
    assert drawn == ["Table 6 row 3"]


def test_the_command_writes_the_gap_figure(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Rule: --gap writes the PNG after the table and says so last."""
    out = tmp_path / "fig7.png"
    assert main(["paper", "--table", "5", "--gap", str(out)]) == 0
    assert capsys.readouterr().out.splitlines() == [*TABLE_5, f"wrote {out}"]
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--table", "7"], "--table must be 5 or 6 (got 7)"),
        (["--engine", "warp"], "--engine: unknown engine 'warp' (known: simpy, reference)"),
        (["--detector", "box"], "--detector must be 'sat' or 'paper' (got 'box')"),
        (["--gap", "g.png"], "--gap plots one table: give --table 5 or --table 6 as well"),
    ],
)
def test_bad_options_exit_2(
    args: list[str], message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    """Rule: each bad option: exit 2, its whole message, no table."""
    assert main(["paper", *args]) == 2
    out = capsys.readouterr()
    assert (out.out, out.err) == ("", f"devs-crash: error: {message}\n")
