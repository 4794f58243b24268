"""The reconstruct command's whole run in-process (round 4): what it prints and the three files.

In-process, so mutmut maps it to the command's body (tests/reconstruction/test_cli_reconstruct.py
runs the same command with its Monte Carlo draws, minutes per test). Known answer: the fit of
examples/reconstruct_paper_demo.toml as docs/guides/reconstruction.md reports it (GV80
60.06 km/h, Morning 22.17 km/h against the demo's 60.0 and 21.88), with ``--samples 0`` (no
region) and the default workers (two processes; the fit is the same with one).
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from coupled_models.runfile import validate_run_file
from devs_crash_cli import main
from reconstruction import validate_report

CASE = Path(__file__).resolve().parents[2] / "examples" / "reconstruct_paper_demo.toml"


def _stage(name: str, total: int, step: int) -> list[str]:
    return [f"{name}: {i}/{total}" for i in range(step, total + 1, step)]


SUMMARY = [
    "case paper_demo_reconstruction: every evidence item within 3 sigma "
    "(worst rest.gv80.x: +0.54 sigma)",
    "  vehicles.gv80.speed_kmh = 60.06 km/h",
    "  vehicles.gv80.offset = -4.54 m",
    "  vehicles.morning.speed_kmh = 22.17 km/h",
    "  evidence rest.gv80.x: measured 58.2328, fitted 58.2869 (+0.54 sigma)",
    "  evidence rest.gv80.y: measured 49.081, fitted 49.1018 (+0.21 sigma)",
    "  evidence rest.gv80.heading: measured 87.3838, fitted 87.373 (-0.01 sigma)",
    "  evidence rest.morning.x: measured 64.4564, fitted 64.4157 (-0.41 sigma)",
    "  evidence rest.morning.y: measured 54.2793, fitted 54.2861 (+0.07 sigma)",
    "  evidence rest.morning.heading: measured 278.761, fitted 279.067 (+0.15 sigma)",
]


def test_reconstruct_prints_its_progress_and_fit_and_writes_three_files(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Rule: progress by stage, the fit's summary, then one line per file written."""
    report, run, png = tmp_path / "r.json", tmp_path / "run.json", tmp_path / "p.png"
    argv = ["reconstruct", str(CASE), "-o", str(report), "--run", str(run), "-n", "0"]
    assert main([*argv, "--plot", str(png)]) == 0
    local = "local search (generations)"
    assert capsys.readouterr().out.splitlines() == [
        *_stage("global search (generations)", 20, 4),
        "least squares: 1/1",
        *_stage(local, 12, 2),
        "least squares: 1/1",
        *_stage("local search, narrower (generations)", 12, 2),
        "least squares: 1/1",
        *SUMMARY,
        f"wrote {png}",
        f"wrote {report}",
        f"wrote {run} (devs-crash replay {run})",
    ]
    written = json.loads(report.read_text(encoding="utf-8"))
    validate_report(written)
    assert written["best_run"]["path"] == str(run)  # the report names the run file written
    assert validate_run_file(run) == "run file (185 frames, collision: True)"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["p.png", "r.json", "run.json"]


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        # --workers 0 was taken as the default (two processes) before round 4; sweep refuses it
        (["-w", "0"], "--workers must be >= 1 (got 0)"),
        (["-w", "-3"], "--workers must be >= 1 (got -3)"),
        (["--executor", "nope"], "--executor: unknown executor 'nope' (known: local, dask)"),
        (["--executor", "dask"], "--executor dask needs --scheduler tcp://HOST:PORT"),
        (["--executor", "dask", "-w", "0"], "--workers must be >= 1 (got 0)"),
        # one worker is allowed (this process): the next check speaks
        (
            ["-w", "1", "--executor", "nope"],
            "--executor: unknown executor 'nope' (known: local, dask)",
        ),
    ],
)
def test_reconstruct_refuses_bad_workers_and_executors_before_any_work(
    tmp_path: Path, extra: list[str], message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    """Rule (sweeps.executors.make_executor, the sweep's rules): exit 2, whole message, no file."""
    argv = [
        "reconstruct",
        str(CASE),
        "-o",
        str(tmp_path / "r.json"),
        "--run",
        str(tmp_path / "x.json"),
    ]
    assert main([*argv, *extra]) == 2
    assert capsys.readouterr().err == f"devs-crash: error: {message}\n"
    assert list(tmp_path.iterdir()) == []
