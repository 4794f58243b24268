"""Commands ``plot`` (gap, speed and top-view PNGs) and ``export`` (GIF / MP4 of the top view)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from .app import UsageProblem, app
from .checks import distinct, input_file, output_file, output_folder

# Each command is a plain function registered after it with ``app.command()(f)``, not
# decorated: mutmut never mutates a decorated function (see ``app.py``).
__all__ = ["export", "plot"]


def plot(
    runs: Annotated[
        list[Path], typer.Argument(help="Run files (.json); several overlay their gaps.")
    ],
    output: Annotated[
        Path, typer.Option("--output", "-o", help="Folder for the PNGs (made if missing).")
    ] = Path("."),
    dpi: Annotated[int, typer.Option(help="Dots per inch of the PNGs.")] = 120,
) -> None:
    """Draw gap and speed versus time and the top-view trajectory (the paper's Fig. 7/8)."""
    from animation.plots import plot_files

    if dpi < 10:
        raise UsageProblem(f"'--dpi' must be >= 10 (got {dpi})")
    for r in runs:
        input_file("run file", r)
    out = output_folder("--output", output)
    for path in plot_files(runs, out, dpi=dpi, make_dir=True):
        typer.echo(f"wrote {path}")


app.command()(plot)


def export(
    run: Annotated[Path, typer.Argument(help="Run file (.json).")],
    gif: Annotated[Path | None, typer.Option("--gif", help="GIF to write (Pillow).")] = None,
    mp4: Annotated[Path | None, typer.Option("--mp4", help="MP4 to write (needs ffmpeg).")] = None,
    fps: Annotated[int, typer.Option(help="Video frames per second.")] = 20,
    speed: Annotated[float, typer.Option(help="Playback speed: 2 plays twice as fast.")] = 1.0,
    dpi: Annotated[int, typer.Option(help="Pixels per inch (the frame is 7 inches wide).")] = 100,
) -> None:
    """Write an animation of the run's top view as a GIF and/or an MP4."""
    from animation.export import FFMPEG_HELP, export_animation, frame_times
    from animation.runs import load_run

    if gif is None and mp4 is None:
        raise UsageProblem("export: say what to write: --gif FILE.gif and/or --mp4 FILE.mp4")
    if dpi < 10:
        raise UsageProblem(f"'--dpi' must be >= 10 (got {dpi})")
    input_file("run file", run)
    targets = []
    if gif is not None:
        targets.append(("gif", output_file("--gif", gif, (".gif",))))
    if mp4 is not None:
        targets.append(("mp4", output_file("--mp4", mp4, (".mp4",))))
    distinct([("RUN", run), ("--gif", gif), ("--mp4", mp4)])
    data = load_run(run)
    n = len(frame_times(data, fps, speed))  # checks --fps / --speed before any writing
    if mp4 is not None:
        from animation.canvas import ffmpeg_path

        if ffmpeg_path() is None:
            raise UsageProblem(FFMPEG_HELP)
    # all or nothing: each is written beside its target first, and both are moved into place
    # only once every one is complete (an MP4 failing after the GIF leaves neither)
    parts = [
        (kind, path, path.with_name(f".{path.stem}.part{path.suffix}")) for kind, path in targets
    ]
    try:
        for kind, path, part in parts:
            export_animation(data, part, fps=fps, speed=speed, dpi=dpi, kind=kind, shown=path)
        for _, path, part in parts:
            part.replace(path)
    finally:
        for _, _, part in parts:
            part.unlink(missing_ok=True)
    for _, path, _ in parts:
        typer.echo(f"wrote {path} ({n} frames at {fps} fps)")


app.command()(export)
