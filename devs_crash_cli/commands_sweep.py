"""Commands ``sweep`` (a parameter grid, locally or on Dask) and ``sweep-plot`` (its collision map)."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated, Any

import typer

from coupled_models import DEMO_SCENARIO
from devs_crash import ENGINES

from .app import UsageProblem, app
from .checks import POINT_BYTES, POINT_LIMIT, check_size, distinct, input_file, output_file

# Each command is a plain function registered after it with ``app.command()(f)``, not
# decorated: mutmut never mutates a decorated function (see ``app.py``).
__all__ = ["sweep", "sweep_plot"]


def _scenario_text(path: Path) -> tuple[str, str]:
    """The scenario file's text and name; ``demo`` (no such file) is the embedded paper demo."""
    if str(path) == "demo" and not path.exists():
        return DEMO_SCENARIO.read_text(encoding="utf-8"), "paper_demo.toml"
    if not path.exists():
        raise UsageProblem(f"{path}: no such scenario file (or give 'demo' for the paper's)")
    input_file("scenario file", path)
    try:
        return path.read_text(encoding="utf-8"), str(path)
    except (OSError, UnicodeDecodeError) as exc:
        raise UsageProblem(f"{path}: cannot read the scenario file ({exc})") from None


class _Progress:
    """A rich progress bar on a terminal, plain ``swept N/M points`` lines otherwise."""

    def __init__(self, label: str) -> None:
        self.tty = sys.stdout.isatty()
        self.label = label
        self.bar: Any = None
        self.task: Any = None

    def __enter__(self) -> _Progress:
        if self.tty:
            from rich.progress import Progress

            self.bar = Progress(transient=False)
            self.bar.start()
        return self

    def __call__(self, done: int, total: int) -> None:
        if self.bar is not None:
            if self.task is None:
                self.task = self.bar.add_task(self.label, total=total)
            self.bar.update(self.task, completed=done)
        else:
            typer.echo(f"swept {done}/{total} points")

    def __exit__(self, *exc: object) -> None:
        if self.bar is not None:
            self.bar.stop()


def sweep(
    scenario: Annotated[Path, typer.Argument(help="Scenario file (TOML), or 'demo'.")],
    grid: Annotated[
        list[str],
        typer.Option(
            "--grid",
            "-g",
            help="A swept key: KEY=start:stop:step (inclusive) or KEY=a,b,c (repeatable).",
        ),
    ],
    output: Annotated[Path, typer.Option("--output", "-o", help="Results CSV.")] = Path(
        "sweep.csv"
    ),
    executor: Annotated[str, typer.Option(help="local (process pool) or dask.")] = "local",
    scheduler: Annotated[
        str | None, typer.Option(help="Dask scheduler address, tcp://HOST:PORT.")
    ] = None,
    workers: Annotated[
        int | None, typer.Option(help="Local processes (default: all cores; 1: no pool).")
    ] = None,
    chunk_size: Annotated[
        int | None, typer.Option(help="Points per chunk (default: auto).")
    ] = None,
    resume: Annotated[
        bool, typer.Option(help="Keep the chunks an interrupted sweep finished.")
    ] = False,
    engine: Annotated[str, typer.Option("--engine", "-e", help="simpy or reference.")] = "simpy",
    safety: Annotated[
        bool, typer.Option(help="Add each run's TTC / PET / DRAC measures to the rows (slower).")
    ] = False,
    plot: Annotated[
        Path | None, typer.Option(help="Also draw the collision map (PNG) of two swept keys.")
    ] = None,
    parquet: Annotated[
        Path | None, typer.Option(help="Also write the results as Parquet (needs pyarrow).")
    ] = None,
    yes: Annotated[
        bool, typer.Option("--yes", "-y", help="Run even a grid of very many points.")
    ] = False,
) -> None:
    """Run a scenario over a grid of values: one seeded run per point, results to CSV."""
    from sweeps.errors import SweepInterrupted
    from sweeps.executors import make_executor
    from sweeps.grid import grid_size, parse_grid
    from sweeps.runner import SweepSpec
    from sweeps.store import parts_dir, write_parquet
    from sweeps.sweep import run_sweep

    if engine not in ENGINES:
        raise UsageProblem(f"--engine: unknown engine {engine!r} (known: {', '.join(ENGINES)})")
    text, source = _scenario_text(scenario)
    for path, option, suffixes in (
        (output, "--output", ()),
        (plot, "--plot", (".png",)),
        (parquet, "--parquet", ()),
    ):
        if path is not None:
            output_file(option, path, suffixes)
    inputs = [("SCENARIO", scenario)] if scenario.is_file() else []
    distinct(
        [
            *inputs,
            ("--output", output),
            ("--output", parts_dir(output)),
            ("--plot", plot),
            ("--parquet", parquet),
        ]
    )
    check_size(
        "grid points (the product of the --grid axes)",
        grid_size(grid),
        POINT_LIMIT,
        POINT_BYTES,
        yes,
        "use fewer or coarser --grid axes (a larger step)",
    )
    spec = SweepSpec(text, source, parse_grid(grid), engine, safety)
    if plot is not None and len(spec.grid.axes) != 2:
        raise UsageProblem(f"--plot {plot}: a collision map needs exactly two --grid keys")
    if parquet is not None:
        try:
            import pyarrow  # noqa: F401
        except ImportError:
            raise UsageProblem(
                f"--parquet {parquet}: needs pyarrow (pip install pyarrow)"
            ) from None
    pool = make_executor(executor, workers, scheduler)
    try:
        with _Progress(f"sweeping {len(spec.grid)} points") as progress:
            report = run_sweep(spec, output, pool, chunk_size, resume, progress)
    except SweepInterrupted as exc:
        typer.echo(f"devs-crash: sweep interrupted: {exc}", err=True)
        raise
    typer.echo(
        f"{report.points} points in {report.chunks} chunks ({report.resumed} resumed): "
        f"{report.collided} collisions; wrote {output}"
    )
    if parquet is not None:
        write_parquet(parquet, report.header, report.rows)
        typer.echo(f"wrote {parquet}")
    if plot is not None:
        from sweeps.plot import plot_collision_map

        plot_collision_map(report.rows, spec.grid.keys[0], spec.grid.keys[1], plot)
        typer.echo(f"wrote {plot}")


app.command()(sweep)


def sweep_plot(
    results: Annotated[Path, typer.Argument(help="A sweep's results CSV.")],
    x: Annotated[
        str, typer.Option("--x", help="Swept key on the x axis (default: the first).")
    ] = "",
    y: Annotated[
        str, typer.Option("--y", help="Swept key on the y axis (default: the second).")
    ] = "",
    output: Annotated[Path, typer.Option("--output", "-o", help="PNG to write.")] = Path(
        "collision_map.png"
    ),
) -> None:
    """Draw the collision map (collision yes/no, ΔV of each vehicle) of a sweep's CSV."""
    from sweeps.plot import plot_collision_map, read_results

    input_file("results file", results)
    output_file("--output", output, (".png",))
    distinct([("RESULTS", results), ("--output", output)])
    rows, keys = read_results(results)
    if not (x and y) and len(keys) < 2:
        raise UsageProblem(f"{results}: a collision map needs two swept keys (found {len(keys)})")
    plot_collision_map(rows, x or keys[0], y or keys[1], output)
    typer.echo(f"wrote {output}")


app.command(name="sweep-plot")(sweep_plot)
