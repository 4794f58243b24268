"""The sweep command's progress on a terminal (a rich bar) and the demo's name in its messages."""

from __future__ import annotations

import io
import sys
from pathlib import Path

import pytest

from devs_crash_cli import main
from devs_crash_cli.commands_sweep import _Progress


class Terminal(io.StringIO):
    """A stdout that says it is a terminal (as an interactive shell's is)."""

    def isatty(self) -> bool:
        return True


def test_on_a_terminal_the_progress_is_one_bar(monkeypatch: pytest.MonkeyPatch) -> None:
    """Rule (_Progress): a terminal gets one rich task, labelled, with its total; no ``swept`` lines.

    The task is made once and its completion updated at each call.
    """
    monkeypatch.setattr(sys, "stdout", Terminal())
    progress = _Progress("sweeping 3 points")
    assert progress.tty is True and progress.label == "sweeping 3 points"
    with progress:
        progress(0, 3)
        progress(2, 3)
        first = progress.task
        progress(3, 3)
        assert progress.task == first  # one task for the whole sweep
    (task,) = progress.bar.tasks
    assert (task.description, task.total, task.completed) == ("sweeping 3 points", 3, 3)
    assert "swept" not in sys.stdout.getvalue()


def test_off_a_terminal_the_progress_is_lines(capsys: pytest.CaptureFixture[str]) -> None:
    """Rule: not a terminal (a pipe, a log): one ``swept N/M points`` line per call, no bar."""
    progress = _Progress("x")
    assert progress.tty is False
    with progress:
        progress(0, 2)
        progress(2, 2)
    assert progress.bar is None
    assert capsys.readouterr().out == "swept 0/2 points\nswept 2/2 points\n"


def test_the_demo_is_named_paper_demo_in_messages(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Rule: ``sweep demo`` names the embedded scenario ``paper_demo.toml`` in its errors."""
    argv = [
        "sweep",
        "demo",
        "--grid",
        "vehicles.gv80.speed_kmh=50,-1",
        "-o",
        str(tmp_path / "s.csv"),
    ]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("devs-crash: error: --grid vehicles.gv80.speed_kmh=-1: paper_demo.toml: ")
    assert list(tmp_path.iterdir()) == []


def test_a_sweep_on_a_terminal_labels_its_bar_with_the_points(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Rule: the sweep's bar reads ``sweeping N points`` (N, the grid's points: 2 here)."""
    terminal = Terminal()
    monkeypatch.setattr(sys, "stdout", terminal)
    out = tmp_path / "s.csv"
    argv = ["sweep", "demo", "--grid", "vehicles.gv80.speed_kmh=50,60", "-o", str(out)]
    assert main([*argv, "--workers", "1"]) == 0
    shown = terminal.getvalue()
    assert "sweeping 2 points " in shown and "swept" not in shown
    assert shown.endswith(f"2 points in 2 chunks (0 resumed): 1 collisions; wrote {out}\n")
