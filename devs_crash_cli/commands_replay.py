"""Command ``replay``: a run file as one self-contained HTML page (2D, or 3D with ``--3d``)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from animation import load_run, write_replay

from .app import app
from .checks import distinct, input_file, output_file

# Each command is a plain function registered after it with ``app.command()(f)``, not
# decorated: mutmut never mutates a decorated function (see ``app.py``).
__all__ = ["replay"]


def replay(
    run_file: Annotated[Path, typer.Argument(help="A run file (devs-crash run/demo -o RUN.json).")],
    output: Annotated[Path, typer.Option("--output", "-o", help="The HTML file to write.")] = Path(
        "replay.html"
    ),
    three_d: Annotated[
        bool,
        typer.Option(
            "--3d",
            help="3D view with three.js (shipped in the wheel; in a git checkout, run `npm ci`).",
        ),
    ] = False,
    title: Annotated[str | None, typer.Option("--title", help="Page heading.")] = None,
) -> None:
    """Write a replay page that opens offline by double-click: map, vehicles, lights, collision."""
    input_file("run file", run_file)
    output_file("--output", output, (".html", ".htm"))
    distinct([("RUN_FILE", run_file), ("--output", output)])
    run = load_run(run_file)
    path = write_replay(run, output, three_d=three_d, title=title)
    size = path.stat().st_size / 1024
    view = "3D (three.js) with 2D fallback" if three_d else "2D"
    typer.echo(f"wrote {path} ({size:.0f} KiB, {view}); open it in a browser")


app.command()(replay)
