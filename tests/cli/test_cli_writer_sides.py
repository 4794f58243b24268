"""The run command's schedule writer from both sides: a good run completes it, a crash or an interrupt never does.

Each test first runs the command in this process (the good side: both files complete, no
``.part``), then in a child process that fails: the disk fills (RLIMIT_FSIZE) or SIGTERM
arrives while the schedule streams. The child imports the code this test runs, so under
mutmut it runs the same mutant (the in-process run is what maps the test to the code).
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import devs_crash
import devs_crash_cli
import devs_crash_cli.commands_run
from coupled_models import DEMO_SCENARIO
from devs_crash_cli import main

CODE_ROOT = str(Path(devs_crash_cli.__file__).resolve().parent.parent)
CHILD = """
import resource, signal, sys
from devs_crash_cli import main
signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
limit = int(sys.argv[1])
if limit:
    resource.setrlimit(resource.RLIMIT_FSIZE, (limit, resource.RLIM_INFINITY))
sys.exit(main(sys.argv[2:]))
"""


def child(limit: int, *args: str, cwd: Path) -> subprocess.Popen[str]:
    env = {
        **os.environ,
        "PYTHONPATH": os.pathsep.join([CODE_ROOT, os.environ.get("PYTHONPATH", "")]),
    }
    return subprocess.Popen(
        [sys.executable, "-c", CHILD, str(limit), *args],
        cwd=cwd,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def good_run(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The good side, in this process: the run file and the schedule, both complete."""
    out, sched = tmp_path / "good.json", tmp_path / "good.jsonl"
    assert main(["demo", "-o", str(out), "--schedule", str(sched)]) == 0
    assert capsys.readouterr().out.splitlines()[-2:] == [f"wrote {sched}", f"wrote {out}"]
    assert json.loads(sched.read_text(encoding="utf-8").splitlines()[0])  # a whole header line
    assert not (tmp_path / "good.jsonl.part").exists()
    out.unlink()
    sched.unlink()


def test_a_full_disk_never_completes_the_schedule(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Crash side: cut at 2 kB, the schedule stays ``s.jsonl.part`` (not moved), no run file, exit 2."""
    good_run(tmp_path, capsys)
    out, sched = tmp_path / "r.json", tmp_path / "s.jsonl"
    proc = child(2048, "demo", "-o", str(out), "--schedule", str(sched), cwd=tmp_path)
    _, err = proc.communicate()
    assert proc.returncode == 2, err
    assert "[Errno 27] File too large" in err and "Traceback" not in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.jsonl.part"]


def test_an_interrupt_leaves_no_schedule_at_all(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Interrupt side: SIGTERM while the schedule streams leaves nothing (not even the part), exit 143."""
    good_run(tmp_path, capsys)
    out, sched = tmp_path / "r.json", tmp_path / "s.jsonl"
    args = ["run", str(DEMO_SCENARIO), "-o", str(out), "--schedule", str(sched)]
    args += ["-s", "scenario.until=2000", "-s", "scenario.sample_interval=0.05"]
    proc = child(0, *args, cwd=tmp_path)
    part = tmp_path / "s.jsonl.part"
    while not part.exists() and proc.poll() is None:
        time.sleep(0.05)
    assert proc.poll() is None
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate()
    assert proc.returncode == 143, err
    assert sorted(p.name for p in tmp_path.iterdir()) == []


def test_reference_engine_without_schedule(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Rule: the engine asked for runs (and is named) also without --schedule."""
    out = tmp_path / "r.json"
    assert main(["run", str(DEMO_SCENARIO), "-o", str(out), "-e", "reference"]) == 0
    assert (
        capsys.readouterr().out.splitlines()[0].endswith("23 transitions on the reference engine")
    )
    assert json.loads(out.read_text(encoding="utf-8"))["scenario"]["engine"] == "reference"


def test_schedule_and_output_on_one_file(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Rule: --schedule equal to -o is refused whole, naming both options."""
    same = tmp_path / "x.json"
    assert main(["demo", "-o", str(same), "--schedule", str(same)]) == 2
    assert capsys.readouterr().err == (
        f"devs-crash: error: --schedule {same}: the same file as --output; give each a different name\n"
    )
    assert list(tmp_path.iterdir()) == []


class _InterruptedOpening(devs_crash.JsonLinesWriter):
    """The real writer, with a real SIGTERM arriving just after it made ``PATH.part``."""

    def __init__(self, path: Path, model: str) -> None:
        super().__init__(path, model)
        os.kill(os.getpid(), signal.SIGTERM)  # main()'s handler raises Interrupted here
        time.sleep(5)  # not reached: the handler runs at once


def test_an_interrupt_while_the_schedule_opens_leaves_nothing(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """Interrupt side, the narrowest window: SIGTERM while the writer is being made.

    ``PATH.part`` exists but the run has not started: still nothing is left, exit 143.

    Found when ``test_cli_interrupt.py`` sent SIGTERM as soon as the part appeared and, under
    load, once left ``s.jsonl.part`` (the writer used to be made outside the cleanup).
    """
    monkeypatch.setattr(devs_crash_cli.commands_run, "JsonLinesWriter", _InterruptedOpening)
    out, sched = tmp_path / "r.json", tmp_path / "s.jsonl"
    assert main(["demo", "-o", str(out), "--schedule", str(sched)]) == 143
    assert capsys.readouterr().err == (
        "devs-crash: interrupted (SIGTERM); nothing half-written was left\n"
    )
    assert sorted(p.name for p in tmp_path.iterdir()) == []


class _InterruptedBeforeOpening(devs_crash.JsonLinesWriter):
    """The real writer, with a real SIGTERM arriving before it made ``PATH.part``."""

    def __init__(self, path: Path, model: str) -> None:
        os.kill(os.getpid(), signal.SIGTERM)  # main()'s handler raises Interrupted here
        super().__init__(path, model)


def test_an_interrupt_before_the_schedule_opens_is_still_143(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """Interrupt side: SIGTERM before ``PATH.part`` exists: nothing to remove, still exit 143.

    The cleanup must not fail on the missing part (a FileNotFoundError would turn the
    interrupt into exit 2).
    """
    monkeypatch.setattr(devs_crash_cli.commands_run, "JsonLinesWriter", _InterruptedBeforeOpening)
    out, sched = tmp_path / "r.json", tmp_path / "s.jsonl"
    assert main(["demo", "-o", str(out), "--schedule", str(sched)]) == 143
    assert capsys.readouterr().err == (
        "devs-crash: interrupted (SIGTERM); nothing half-written was left\n"
    )
    assert sorted(p.name for p in tmp_path.iterdir()) == []


def test_a_folder_in_the_parts_place_is_a_clear_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Crash side, before the writer exists: ``PATH.part`` is a folder, so it cannot be opened.

    Exit 2 with the operating system's words naming the part, no run file, the folder left
    as it was (nothing to close: the writer was never made).
    """
    out, sched = tmp_path / "r.json", tmp_path / "s.jsonl"
    (tmp_path / "s.jsonl.part").mkdir()
    assert main(["demo", "-o", str(out), "--schedule", str(sched)]) == 2
    assert capsys.readouterr().err == (
        f"devs-crash: error: [Errno 21] Is a directory: '{tmp_path / 's.jsonl.part'}'\n"
    )
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.jsonl.part"]
    assert list((tmp_path / "s.jsonl.part").iterdir()) == []
