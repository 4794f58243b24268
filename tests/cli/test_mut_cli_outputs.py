"""The command bodies that write files (round 4): plot, export, replay, sweep, teach, ncap, validate.

In-process (``main([...])``), so mutmut maps each test to the command it runs. The refusals
are compared whole (the checks' documented messages, devs_crash_cli/checks.py), with exit 2.
"""

from __future__ import annotations

import os
import re
import signal
import sys
from pathlib import Path

import matplotlib
import pytest

import devs_crash_cli.commands_sweep
from devs_crash_cli import main

ROOT = Path(__file__).resolve().parents[2]
SPEEDS = ["--grid", "vehicles.gv80.speed_kmh=50,60"]


@pytest.fixture(scope="module")
def demo_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The demo's run file (the paper's intersection crash)."""
    path = tmp_path_factory.mktemp("run") / "demo.json"
    assert main(["demo", "-o", str(path)]) == 0
    return path


def _refused(argv: list[str], message: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(argv) == 2
    assert capsys.readouterr().err == f"devs-crash: error: {message}\n"


def _refuses_itself_as_output(
    command: str,
    source: Path,
    copy: Path,
    flag: str,
    role: str,
    capsys: pytest.CaptureFixture[str],
    option: str = "",
) -> None:
    """Rule (checks.distinct): an input given again as the output is refused.

    ``source`` is copied to ``copy``, which is then both the input and ``flag``'s output:
    exit 2, and the message names the option (``option``, the long name of a short
    ``flag``), the file and the input's role.
    """
    copy.write_bytes(source.read_bytes())
    _refused(
        [command, str(copy), flag, str(copy)],
        f"{option or flag} {copy}: the same file as {role}; give each a different name",
        capsys,
    )


def test_plot_and_validate_name_a_missing_run_file(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Rule (checks.input_file): what the file is, its path, 'no such file'."""
    none = tmp_path / "none.json"
    _refused(["plot", str(none)], f"run file '{none}': no such file", capsys)
    _refused(["validate", str(none)], f"file '{none}': no such file", capsys)


def test_export_refuses_its_run_as_the_gif_and_a_bad_mp4_name(
    tmp_path: Path, demo_run: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Rule (checks.distinct, output_file): an output may not be the input; names by option."""
    # a run file named like a GIF, and one named like an MP4
    _refuses_itself_as_output("export", demo_run, tmp_path / "run.gif", "--gif", "RUN", capsys)
    _refuses_itself_as_output("export", demo_run, tmp_path / "run.mp4", "--mp4", "RUN", capsys)
    png = tmp_path / "a.png"
    _refused(
        ["export", str(demo_run), "--gif", str(png)],
        f"--gif {png}: the file name must end in .gif",
        capsys,
    )
    avi = tmp_path / "a.avi"
    _refused(
        ["export", str(demo_run), "--mp4", str(avi)],
        f"--mp4 {avi}: the file name must end in .mp4",
        capsys,
    )
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.gif", "run.mp4"]


def test_export_needs_ffmpeg_only_for_an_mp4(
    tmp_path: Path,
    demo_run: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    """Rule: without ffmpeg a GIF is still written and an MP4 refused with the install help.

    ffmpeg made absent the way a user does: matplotlib's ``animation.ffmpeg_path`` naming a
    program that is not on PATH.
    """
    from animation.export import FFMPEG_HELP

    monkeypatch.setitem(matplotlib.rcParams, "animation.ffmpeg_path", "no-such-ffmpeg-here")
    gif = tmp_path / "a.gif"
    argv = ["export", str(demo_run), "--fps", "1", "--dpi", "20"]
    assert main([*argv, "--gif", str(gif)]) == 0
    assert re.fullmatch(
        rf"wrote {re.escape(str(gif))} \(\d+ frames at 1 fps\)\n", capsys.readouterr().out
    )
    assert gif.read_bytes()[:6] == b"GIF89a"
    _refused([*argv, "--mp4", str(tmp_path / "a.mp4")], FFMPEG_HELP, capsys)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.gif"]


def test_replay_says_what_it_wrote_2d_and_3d(
    tmp_path: Path, demo_run: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Rule: the page's size in KiB (1024 bytes, rounded) and its view; the run may not be the page."""
    for flag, view in (([], "2D"), (["--3d"], "3D (three.js) with 2D fallback")):
        out = tmp_path / f"r{len(flag)}.html"
        assert main(["replay", str(demo_run), "-o", str(out), *flag]) == 0
        kib = f"{out.stat().st_size / 1024:.0f}"
        assert capsys.readouterr().out == (
            f"wrote {out} ({kib} KiB, {view}); open it in a browser\n"
        )
    assert main(["replay", str(demo_run), "-o", str(tmp_path / "r0.html")]) == 0
    sizes = {p.stat().st_size for p in tmp_path.glob("r*.html")}
    assert len(sizes) == 2 and min(sizes) > 1025 * 10  # 3D embeds three.js: a different size
    none = tmp_path / "none.json"
    _refused(["replay", str(none)], f"run file '{none}': no such file", capsys)
    _refuses_itself_as_output(
        "replay", demo_run, tmp_path / "run.html", "-o", "RUN_FILE", capsys, "--output"
    )


def test_teach_draws_only_the_levels_asked(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """Rule: ``--depth 0`` draws the root alone; no depth draws its components' boxes too."""
    monkeypatch.chdir(ROOT)
    shallow, whole = tmp_path / "d0.html", tmp_path / "all.html"
    assert main(["teach", "examples.gpt:GPT", "-u", "5", "--depth", "0", "-o", str(shallow)]) == 0
    assert main(["teach", "examples.gpt:GPT", "-u", "5", "-o", str(whole)]) == 0
    box = '<g class="box atomic depth-1" data-path="gpt.gen">'
    assert box not in shallow.read_text(encoding="utf-8")
    assert box in whole.read_text(encoding="utf-8")


def test_trace_refusal_whole(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """Rule: no end time and no transition limit: exit 2, the whole reason."""
    monkeypatch.chdir(ROOT)
    message = "give --until or --max-transitions: a model need not stop by itself"
    _refused(["trace", "examples.gpt:GPT"], message, capsys)


def test_ncap_aeb_reaches_the_vru_matrix(capsys: pytest.CaptureFixture[str]) -> None:
    """Known answer: CPNA with AEB avoids the 20 km/h point the no-AEB run hits at 2.704 s."""
    assert main(["ncap", "cpna", "--aeb"]) == 0
    on = capsys.readouterr().out.splitlines()
    assert on[1].split() == ["cpna", "on", "20", "5", "25", "-", "avoided", "-", "20.0"]
    assert main(["ncap", "cpna"]) == 0
    off = capsys.readouterr().out.splitlines()
    assert off[1].split() == ["cpna", "off", "20", "5", "25", "2.704", "20.0", "25.0", "20.0"]


def test_sweep_without_pyarrow_refuses_parquet(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """Rule: ``--parquet`` needs pyarrow; without it, exit 2 naming the file and the fix.

    pyarrow made absent the way Python sees a missing module (``sys.modules[name] = None``).
    """
    monkeypatch.setitem(sys.modules, "pyarrow", None)
    out, pq = tmp_path / "s.csv", tmp_path / "s.parquet"
    argv = ["sweep", "demo", *SPEEDS, "-o", str(out), "--parquet", str(pq), "--workers", "1"]
    _refused(argv, f"--parquet {pq}: needs pyarrow (pip install pyarrow)", capsys)
    assert list(tmp_path.iterdir()) == []
    assert main([*argv[:-4], "--workers", "1"]) == 0  # no --parquet: pyarrow not needed
    assert capsys.readouterr().out.splitlines()[-1].endswith(f"collisions; wrote {out}")


class _StoppedProgress(devs_crash_cli.commands_sweep._Progress):
    """The real progress lines, with a real SIGTERM to this process after the first chunk."""

    def __call__(self, done: int, total: int) -> None:
        super().__call__(done, total)
        if done:
            os.kill(os.getpid(), signal.SIGTERM)  # main()'s handler raises Interrupted here


def test_an_interrupted_sweep_says_so_on_stderr(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """Rule: SIGTERM: exit 143; stderr says how many chunks are kept and how to resume."""
    monkeypatch.setattr(devs_crash_cli.commands_sweep, "_Progress", _StoppedProgress)
    out = tmp_path / "s.csv"
    argv = ["sweep", "demo", *SPEEDS, "-o", str(out), "--workers", "1", "--chunk-size", "1"]
    assert main(argv) == 143
    captured = capsys.readouterr()
    assert captured.out == "swept 0/2 points\nswept 1/2 points\n"
    assert captured.err == (
        f"devs-crash: sweep interrupted: 1 of 2 chunks kept in {out}.parts; rerun with --resume\n"
        "devs-crash: interrupted (SIGTERM); nothing half-written was left\n"
    )


def test_sweep_plot_needs_both_keys_of_a_one_key_sweep(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Rule: a one-key CSV with only ``--x``: still two keys missing one, exit 2 (not a crash)."""
    csv = tmp_path / "one.csv"
    assert main(["sweep", "demo", *SPEEDS, "-o", str(csv), "--workers", "1"]) == 0
    capsys.readouterr()
    png = tmp_path / "m.png"
    argv = ["sweep-plot", str(csv), "--x", "vehicles.gv80.speed_kmh", "-o", str(png)]
    _refused(argv, f"{csv}: a collision map needs two swept keys (found 1)", capsys)
    _refused(
        ["sweep-plot", str(csv), "-o", str(csv)],
        f"--output {csv}: the file name must end in .png",
        capsys,
    )
    _refuses_itself_as_output(
        "sweep-plot", csv, tmp_path / "r.png", "-o", "RESULTS", capsys, "--output"
    )


def test_the_sweeps_plot_is_sweep_plots_map_of_its_csv(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Rule: ``sweep --plot`` puts the first grid key on x and the second on y.

    As ``sweep-plot`` of the CSV does by default: the same PNG bytes (the plot is
    deterministic); the keys swapped draw another.
    """
    out, png, again = tmp_path / "s.csv", tmp_path / "a.png", tmp_path / "b.png"
    grid = ["--grid", "vehicles.gv80.speed_kmh=50,60", "--grid", "vehicles.morning.speed_kmh=20,30"]
    assert main(["sweep", "demo", *grid, "-o", str(out), "--plot", str(png), "--workers", "1"]) == 0
    assert main(["sweep-plot", str(out), "-o", str(again)]) == 0
    flipped = tmp_path / "c.png"
    argv = ["sweep-plot", str(out), "-o", str(flipped)]
    assert main([*argv, "--x", "vehicles.morning.speed_kmh", "--y", "vehicles.gv80.speed_kmh"]) == 0
    capsys.readouterr()
    assert png.read_bytes() == again.read_bytes() != flipped.read_bytes()


def _png_width(path: Path) -> int:
    """The width in the PNG's IHDR chunk (bytes 16-20, big-endian)."""
    return int.from_bytes(path.read_bytes()[16:20], "big")


def test_plot_draws_at_the_dpi_asked(
    tmp_path: Path, demo_run: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Rule: ``--dpi`` sets the pixels per inch: half the dpi, half the width (to a pixel)."""
    assert main(["plot", str(demo_run), "-o", str(tmp_path / "a"), "--dpi", "40"]) == 0
    assert main(["plot", str(demo_run), "-o", str(tmp_path / "b"), "--dpi", "80"]) == 0
    capsys.readouterr()
    small, big = (_png_width(tmp_path / d / "demo_gap.png") for d in ("a", "b"))
    assert abs(2 * small - big) <= 1


def test_plot_dpi_from_ten(
    tmp_path: Path, demo_run: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Rule: ``--dpi`` must be >= 10: 9 is refused whole, 10 is drawn."""
    _refused(
        ["plot", str(demo_run), "-o", str(tmp_path), "--dpi", "9"],
        "'--dpi' must be >= 10 (got 9)",
        capsys,
    )
    assert main(["plot", str(demo_run), "-o", str(tmp_path), "--dpi", "10"]) == 0
    assert capsys.readouterr().out == "".join(
        f"wrote {tmp_path / f'demo_{kind}.png'}\n" for kind in ("gap", "speed", "trajectory")
    )


def test_replay_title_is_the_pages(
    tmp_path: Path, demo_run: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Rule: ``--title`` is the page's title (with the view and the program's name)."""
    out = tmp_path / "r.html"
    assert main(["replay", str(demo_run), "-o", str(out), "--title", "Crash at the corner"]) == 0
    capsys.readouterr()
    assert "<title>Crash at the corner (2D) — devs-crash</title>" in out.read_text(encoding="utf-8")


def test_export_needs_a_target_and_replay_an_html_name(
    tmp_path: Path, demo_run: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Rule: export without --gif / --mp4, replay to a non-HTML name: exit 2, whole message."""
    _refused(
        ["export", str(demo_run)],
        "export: say what to write: --gif FILE.gif and/or --mp4 FILE.mp4",
        capsys,
    )
    txt = tmp_path / "r.txt"
    _refused(
        ["replay", str(demo_run), "-o", str(txt)],
        f"--output {txt}: the file name must end in .html or .htm",
        capsys,
    )
    assert list(tmp_path.iterdir()) == []


def test_trace_stops_after_max_transitions(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """Rule: ``--max-transitions 3`` alone ends the trace after the third transition.

    GPT's first three (examples/gpt.py: the generator sends its first job at t = 1): its
    δint and the two δext the job causes (processor, transducer), after the initial states.
    """
    monkeypatch.chdir(ROOT)
    assert main(["trace", "examples.gpt:GPT", "--max-transitions", "3"]) == 0
    lines = capsys.readouterr().out.splitlines()
    kinds = [line.split(": ", 1)[1] for line in lines if line.startswith("  gpt.")]
    assert kinds == [
        *("initial state", "initial state", "initial state", "internal transition (δint)"),
        *("external transition (δext), e = 1.0", "external transition (δext), e = 1.0"),
    ]


def test_the_inputs_and_outputs_are_named_by_option(
    tmp_path: Path, demo_run: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Rule (checks.py): a missing run, a file given for a folder, a folder for a file: whole."""
    none = tmp_path / "none.json"
    _refused(
        ["export", str(none), "--gif", str(tmp_path / "a.gif")],
        f"run file '{none}': no such file",
        capsys,
    )
    a_file = tmp_path / "f.txt"
    a_file.write_text("x", encoding="utf-8")
    _refused(
        ["plot", str(demo_run), "-o", str(a_file)],
        f"--output {a_file}: cannot write here: it is a file, not a folder",
        capsys,
    )
    folder = tmp_path / "d"
    folder.mkdir()
    argv = ["sweep", "demo", *SPEEDS, "-o", str(tmp_path / "s.csv"), "--parquet", str(folder)]
    _refused(argv, f"--parquet {folder}: is a folder; give a file name", capsys)
    argv = ["sweep", "demo", *SPEEDS, "-o", str(folder)]
    _refused(argv, f"--output {folder}: is a folder; give a file name", capsys)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["d", "f.txt"]
    htm = tmp_path / "r.htm"  # the other suffix a page may have
    assert main(["replay", str(demo_run), "-o", str(htm)]) == 0
    assert capsys.readouterr().out.startswith(f"wrote {htm} (")


def test_export_dpi_from_ten(
    tmp_path: Path, demo_run: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Rule: export's ``--dpi`` must be >= 10: 9 is refused whole, 10 is drawn."""
    gif = tmp_path / "a.gif"
    argv = ["export", str(demo_run), "--gif", str(gif), "--fps", "1"]
    _refused([*argv, "--dpi", "9"], "'--dpi' must be >= 10 (got 9)", capsys)
    assert main([*argv, "--dpi", "10"]) == 0
    assert capsys.readouterr().out.startswith(f"wrote {gif} (")


def test_import_xosc_says_each_file_it_wrote(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Rule: one ``wrote`` line per file, scenario first (tests/data/xosc/crossing.xosc)."""
    crossing = ROOT / "tests" / "data" / "xosc" / "crossing.xosc"
    assert main(["import-xosc", str(crossing), "-o", str(tmp_path)]) == 0
    names = ("crossing.toml", "crossing_map.txt", "crossing_catalog.csv")
    assert capsys.readouterr().out == "".join(f"wrote {tmp_path / n}\n" for n in names)
    none = tmp_path / "none.xosc"
    _refused(["import-xosc", str(none)], f"{none}: no such file", capsys)


def test_a_built_in_scenario_name_is_no_input_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """Rule: ``sweep demo`` reads no file named demo, so ``-o demo`` is not "the same file"."""
    monkeypatch.chdir(tmp_path)
    assert main(["sweep", "demo", *SPEEDS, "-o", "demo", "--workers", "1"]) == 0
    assert capsys.readouterr().out.splitlines()[-1].endswith("collisions; wrote demo")
    assert (
        (tmp_path / "demo")
        .read_text(encoding="utf-8")
        .startswith("index,seed,vehicles.gv80.speed_kmh,collided,")
    )
