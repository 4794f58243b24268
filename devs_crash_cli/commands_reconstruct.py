"""Command ``reconstruct``: from a case's evidence back to the impact speeds, with a confidence region."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated, Any

import typer

from coupled_models import write_run
from devs_crash import atomic_write_text

from .app import UsageProblem, app

# Each command is a plain function registered after it with ``app.command()(f)``, not
# decorated: mutmut never mutates a decorated function (see ``app.py``).
__all__ = ["reconstruct"]


class _Progress:
    """Rich bars on a terminal (one per stage), plain ``stage: N/M`` lines when piped."""

    def __init__(self) -> None:
        self.tty = sys.stdout.isatty()
        self.bar: Any = None
        self.tasks: dict[str, Any] = {}
        self.last: dict[str, int] = {}

    def __enter__(self) -> _Progress:
        if self.tty:
            from rich.progress import Progress

            self.bar = Progress(transient=False)
            self.bar.start()
        return self

    def __call__(self, stage: str, done: int, total: int) -> None:
        label = {
            "search": "global search (generations)",
            "restart": "global search again, other seeds (generations)",
            "polish": "least squares",
            "refine": "local search (generations)",
            "zoom": "local search, narrower (generations)",
            "region": "confidence region (draws)",
        }[stage]
        if self.bar is not None:
            if stage not in self.tasks:
                self.tasks[stage] = self.bar.add_task(label, total=total)
            self.bar.update(self.tasks[stage], completed=done)
        elif done == total or done - self.last.get(stage, 0) >= max(1, total // 5):
            self.last[stage] = done
            typer.echo(f"{label}: {done}/{total}")

    def __exit__(self, *exc: object) -> None:
        if self.bar is not None:
            self.bar.stop()


def _writable(path: Path, option: str) -> Path:
    parent = path.resolve().parent
    if path.is_dir() or not parent.is_dir():
        raise UsageProblem(f"{option} {path}: cannot write here (a folder, or no folder {parent})")
    return path


def reconstruct(
    case_path: Annotated[
        Path, typer.Argument(metavar="CASE.toml", help="Reconstruction case file (TOML).")
    ],
    output: Annotated[
        Path, typer.Option("--output", "-o", help="Reconstruction report (JSON).")
    ] = Path("reconstruction.json"),
    run_output: Annotated[
        Path, typer.Option("--run", help="Run file of the best fit (for devs-crash replay).")
    ] = Path("reconstruction_run.json"),
    plot: Annotated[
        Path | None,
        typer.Option(
            "--plot",
            help="Also draw the speeds' distribution and the rest positions (PNG/SVG/PDF).",
        ),
    ] = None,
    samples: Annotated[
        int | None,
        typer.Option(
            "--samples",
            "-n",
            help="Monte Carlo draws of the region (default: the case's; 0: none).",
        ),
    ] = None,
    executor: Annotated[
        str, typer.Option("--executor", help="local (process pool) or dask.")
    ] = "local",
    workers: Annotated[
        int | None, typer.Option("--workers", "-w", help="Processes (local; 1: this process).")
    ] = None,
    scheduler: Annotated[
        str | None, typer.Option("--scheduler", help="Dask scheduler tcp://HOST:PORT.")
    ] = None,
) -> None:
    """Find the impact speeds (and other unknowns) that reproduce a case's evidence, with a confidence region."""
    import os

    from reconstruction import dumps, load_case, validate_report
    from reconstruction import reconstruct as run_reconstruction
    from sweeps.errors import SweepError
    from sweeps.executors import make_executor

    if not case_path.is_file():
        raise UsageProblem(f"{case_path}: no such case file")
    if samples is not None and samples < 0:
        raise UsageProblem(f"--samples must be >= 0 (got {samples})")
    for path, option in ((output, "--output"), (run_output, "--run"), (plot, "--plot")):
        if path is not None:
            _writable(path, option)
    case = load_case(case_path)
    # None is the default; 0 or less goes on to make_executor, which refuses it as sweep's
    n = min(2, os.cpu_count() or 1) if workers is None else workers
    try:
        ex = make_executor(executor, n if executor == "local" else workers, scheduler)
    except SweepError as exc:
        raise UsageProblem(str(exc)) from None
    with _Progress() as progress:
        result = run_reconstruction(case, ex, n, progress, samples, str(run_output))
    validate_report(result.report)
    atomic_write_text(output, dumps(result.report))  # all or nothing, as every writer
    write_run(result.run, run_output)
    for line in summary(result.report):
        typer.echo(line)
    if plot is not None:
        from reconstruction.plot import plot_reconstruction

        plot_reconstruction(result.report, result.run, plot)
        typer.echo(f"wrote {plot}")
    typer.echo(f"wrote {output}")
    typer.echo(f"wrote {run_output} (devs-crash replay {run_output})")


app.command()(reconstruct)


def summary(report: dict[str, Any]) -> list[str]:
    """A few human lines about a reconstruction report."""
    level = report["case"]["confidence"]
    lines = [f"case {report['case']['name']}: {report['fit']['verdict']}"]
    for u in report["unknowns"]:
        region = u.get("region")
        span = f", {level:.0%} region [{region['low']:.2f}, {region['high']:.2f}]" if region else ""
        bound = " (AT A BOUND: widen it)" if u["at_bound"] else ""
        lines.append(f"  {u['name']} = {u['estimate']:.2f} {u['unit']}{span}{bound}")
    for row in report["evidence"]:
        lines.append(
            f"  evidence {row['name']}: measured {row['measured']:g}, fitted "
            f"{'-' if row['predicted'] is None else format(row['predicted'], 'g')} "
            f"({row['normalised']:+.2f} sigma)"
        )
    for s in report["skid"]:
        v = s["speed_kmh_at_braking"]
        span = f" [{v['low']:.1f}, {v['high']:.1f}]" if "low" in v else ""
        lines.append(
            f"  {s['vehicle']}: {s['length']:g} m skid, braking began at {v['estimate']:.1f} km/h{span}"
        )
    for w in report["warnings"]:
        lines.append(f"  warning: {w}")
    return lines
