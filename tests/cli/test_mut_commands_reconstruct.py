"""The reconstruct command's own parts (``devs_crash_cli/commands_reconstruct.py``): progress, paths, summary.

The report below is written by hand to the report schema (``reconstruction/
reconstruction.schema.json``, checked with ``validate_report``) so that every branch of
``summary`` shows: an unknown with a region and one at a bound, evidence with and without
a prediction, a skid with and without an interval, a warning. The lines' format is the
one the command prints (``docs/guides/reconstruction.md`` shows such a summary).
"""

from __future__ import annotations

import io
import sys
from pathlib import Path
from typing import Any

import pytest

from devs_crash_cli import main
from devs_crash_cli.app import UsageProblem
from devs_crash_cli.commands_reconstruct import _Progress, _writable, summary
from reconstruction import validate_report


class Terminal(io.StringIO):
    """A stdout that says it is a terminal (as an interactive shell's is)."""

    def isatty(self) -> bool:
        return True


def _report() -> dict[str, Any]:
    return {
        "format": "devs-crash-reconstruction",
        "schema_version": 2,
        "case": {
            "name": "paper_demo",
            "source": "case.toml",
            "time": 6.0,
            "reference": [0.0, 0.0],
            "samples": 4,
            "seed": 0,
            "confidence": 0.9,
        },
        "unknowns": [
            {
                "name": "vehicles.gv80.speed_kmh",
                "unit": "km/h",
                "low_bound": 30.0,
                "high_bound": 90.0,
                "estimate": 60.004,
                "at_bound": False,
                "region": {"low": 58.125, "high": 61.875, "mean": 60.0, "std": 1.1},
            },
            {
                "name": "impact.friction",
                "unit": "1",
                "low_bound": 0.1,
                "high_bound": 0.9,
                "estimate": 0.9,
                "at_bound": True,
            },
        ],
        "impact_speeds_kmh": {"gv80": {"estimate": 60.0}},
        "evidence": [
            {
                "name": "rest.gv80.x",
                "measured": 58.25,
                "predicted": 58.312537,
                "sigma": 0.5,
                "residual": 0.062537,
                "normalised": 0.125,
            },
            {
                "name": "rest.morning.heading",
                "measured": 120.0,
                "predicted": None,
                "sigma": 5.0,
                "residual": None,
                "normalised": -3.0,
            },
            {
                "name": "rest.morning.y",
                "measured": 0.0,
                "predicted": 2.5e-07,
                "sigma": 0.5,
                "residual": 2.5e-07,
                "normalised": 0.0,
            },
        ],
        "fit": {"cost": 0.1, "evaluations": 10, "reproduced": True, "verdict": "reproduced"},
        "region": None,
        "skid": [
            {
                "vehicle": "gv80",
                "length": 12.5,
                "sigma": 0.5,
                "speed_kmh_at_braking": {"estimate": 64.25, "low": 62.125, "high": 66.5},
            },
            {
                "vehicle": "morning",
                "length": 3.0,
                "sigma": 0.5,
                "speed_kmh_at_braking": {"estimate": 30.0},
            },
        ],
        "best_run": {"path": None, "impacts": 1, "delta_v_kmh": {}},
        "warnings": ["impact.friction is at its bound 0.9"],
    }


def test_summary_whole() -> None:
    """Known answer (the format): every line of the hand-made report's summary.

    Fitted values are shown to 6 significant digits (``g``: 58.312537 as 58.3125, a tiny
    one as 2.5e-07).
    """
    report = _report()
    validate_report(report)
    assert summary(report) == [
        "case paper_demo: reproduced",
        "  vehicles.gv80.speed_kmh = 60.00 km/h, 90% region [58.12, 61.88]",
        "  impact.friction = 0.90 1 (AT A BOUND: widen it)",
        "  evidence rest.gv80.x: measured 58.25, fitted 58.3125 (+0.12 sigma)",
        "  evidence rest.morning.heading: measured 120, fitted - (-3.00 sigma)",
        "  evidence rest.morning.y: measured 0, fitted 2.5e-07 (+0.00 sigma)",
        "  gv80: 12.5 m skid, braking began at 64.2 km/h [62.1, 66.5]",
        "  morning: 3 m skid, braking began at 30.0 km/h",
        "  warning: impact.friction is at its bound 0.9",
    ]


def test_summary_of_a_bare_report() -> None:
    """Rule: no region, no skid, no warning: the case line and the unknowns only."""
    report = _report()
    report["unknowns"] = report["unknowns"][:1]
    del report["unknowns"][0]["region"]
    report.update(evidence=[], skid=[], warnings=[])
    report["case"]["confidence"] = 0.95
    report["fit"]["verdict"] = "NOT reproduced (worst: rest.gv80.x)"
    validate_report(report)
    assert summary(report) == [
        "case paper_demo: NOT reproduced (worst: rest.gv80.x)",
        "  vehicles.gv80.speed_kmh = 60.00 km/h",
    ]


def test_writable_paths(tmp_path: Path) -> None:
    """Rule: a path is writable when it is no folder and its folder exists (returned as given)."""
    assert _writable(tmp_path / "r.json", "--output") == tmp_path / "r.json"
    with pytest.raises(UsageProblem) as err:
        _writable(tmp_path, "--run")
    assert str(err.value) == (
        f"--run {tmp_path}: cannot write here (a folder, or no folder {tmp_path.parent})"
    )
    missing = tmp_path / "no" / "r.png"
    with pytest.raises(UsageProblem) as err:
        _writable(missing, "--plot")
    assert str(err.value) == (
        f"--plot {missing}: cannot write here (a folder, or no folder {tmp_path / 'no'})"
    )


def test_a_relative_path_is_checked_in_the_current_folder(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Rule: ``r.json`` means the current folder's (its parent resolved, not ``.`` taken as is)."""
    monkeypatch.chdir(tmp_path)
    assert _writable(Path("r.json"), "--output") == Path("r.json")
    with pytest.raises(UsageProblem) as err:
        _writable(Path("gone/r.json"), "--output")
    assert str(err.value) == (
        f"--output gone/r.json: cannot write here (a folder, or no folder {tmp_path / 'gone'})"
    )


@pytest.mark.parametrize(
    ("option", "message"),
    [
        ("-o", "--output {p}: cannot write here (a folder, or no folder {p.parent})"),
        ("--run", "--run {p}: cannot write here (a folder, or no folder {p.parent})"),
        ("--plot", "--plot {p}: cannot write here (a folder, or no folder {p.parent})"),
    ],
)
def test_the_command_checks_every_output_first(
    tmp_path: Path, option: str, message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    """Rule: each output option pointing at a folder: exit 2 and its message before any work."""
    case = Path(__file__).resolve().parents[2] / "examples" / "reconstruct_paper_demo.toml"
    folder = tmp_path / "here"
    folder.mkdir()
    args = ["reconstruct", str(case), "-o", str(tmp_path / "r.json")]
    args += ["--run", str(tmp_path / "run.json"), option, str(folder)]
    assert main(args) == 2
    out = capsys.readouterr()
    assert out.err == f"devs-crash: error: {message.format(p=folder)}\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["here"]


def test_bad_samples_and_case(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Rule: a missing case file, negative --samples: exit 2 with the whole message."""
    assert main(["reconstruct", str(tmp_path / "none.toml")]) == 2
    assert capsys.readouterr().err == (
        f"devs-crash: error: {tmp_path / 'none.toml'}: no such case file\n"
    )
    case = Path(__file__).resolve().parents[2] / "examples" / "reconstruct_paper_demo.toml"
    assert main(["reconstruct", str(case), "-n", "-1"]) == 2
    assert capsys.readouterr().err == "devs-crash: error: --samples must be >= 0 (got -1)\n"


def test_plain_progress_lines_when_piped(capsys: pytest.CaptureFixture[str]) -> None:
    """Rule: piped, a stage prints at every fifth of its total and at its end, labelled.

    20 generations: lines at 4, 8, 12, 16, 20 (not at 1-3 or 5-7); a total below 5 prints
    every step; stages are counted apart.
    """
    progress = _Progress()
    assert progress.tty is False
    with progress:
        for done in range(21):
            progress("search", done, 20)
        progress("polish", 1, 3)
        progress("polish", 2, 3)
        progress("refine", 7, 7)
        progress("region", 0, 4)
        progress("region", 1, 4)
    assert progress.bar is None
    assert capsys.readouterr().out.splitlines() == [
        *(f"global search (generations): {k}/20" for k in (4, 8, 12, 16, 20)),
        "least squares: 1/3",
        "least squares: 2/3",
        "local search (generations): 7/7",
        "confidence region (draws): 1/4",
    ]


def test_a_terminal_gets_one_bar_per_stage(monkeypatch: pytest.MonkeyPatch) -> None:
    """Rule: on a terminal each stage is one rich task with its label and total.

    Updated in place, no plain lines; the bar stays when done (not transient).
    """
    monkeypatch.setattr(sys, "stdout", Terminal())
    progress = _Progress()
    assert progress.tty is True
    with progress:
        progress("search", 0, 20)
        progress("search", 10, 20)
        first = progress.tasks["search"]
        progress("search", 20, 20)
        progress("region", 3, 4)
        assert progress.tasks["search"] == first
        assert progress.bar.live.transient is False
        assert progress.bar.live.is_started
    assert not progress.bar.live.is_started
    assert [(t.description, t.total, t.completed) for t in progress.bar.tasks] == [
        ("global search (generations)", 20, 20),
        ("confidence region (draws)", 4, 3),
    ]
    assert "generations): " not in sys.stdout.getvalue()


def test_plain_progress_steps_are_whole_fifths(capsys: pytest.CaptureFixture[str]) -> None:
    """Rule: the step is the whole part of a fifth (12 draws: every 2, not every 2.4)."""
    with _Progress() as progress:
        for done in range(1, 13):
            progress("region", done, 12)
    assert capsys.readouterr().out.splitlines() == [
        f"confidence region (draws): {k}/12" for k in (2, 4, 6, 8, 10, 12)
    ]
