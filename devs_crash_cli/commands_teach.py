"""Command ``teach``: simulate any model ``module:factory`` and write its teaching page (HTML)."""

from __future__ import annotations

import enum
import math
from pathlib import Path
from typing import Annotated

import typer

from devs_crash import ENGINE_NAMES, SimulationResult, simulate
from devs_crash.teach import write_teaching_page

from .app import UsageProblem, app
from .commands_trace import load_model

# Each command is a plain function registered after it with ``app.command()(f)``, not
# decorated: mutmut never mutates a decorated function (see ``app.py``).
__all__ = ["Formalism", "teach"]


class Formalism(enum.StrEnum):
    """Which runs the page shows: both side by side, or one."""

    both = "both"
    parallel = "parallel"
    classic = "classic"


def teach(
    model: Annotated[str, typer.Argument(help="MODULE:FACTORY, e.g. examples.gpt:GPT.")],
    out: Annotated[Path, typer.Option("--out", "-o", help="The HTML page to write.")],
    until: Annotated[
        float, typer.Option("--until", "-u", help="Simulated end time (s).")
    ] = math.inf,
    formalism: Annotated[
        Formalism,
        typer.Option(
            "--formalism", "-f", help="Parallel and Classic DEVS side by side, or one of them."
        ),
    ] = Formalism.both,
    engine: Annotated[
        str, typer.Option("--engine", "-e", help=f"One of {', '.join(ENGINE_NAMES)}.")
    ] = "simpy",
    max_transitions: Annotated[
        int | None, typer.Option("--max-transitions", help="Stop after this many transitions.")
    ] = None,
    depth: Annotated[
        int | None, typer.Option("--depth", help="Levels of the model tree to draw (all).")
    ] = None,
) -> None:
    """Simulate a model and write a self-contained page that steps through its run.

    The page draws the coupling graph (nested coupled models as boxes in boxes), shows the
    messages on the couplings and the states, and steps instant by instant and micro-step
    by micro-step (λ, routing, transitions); it works offline, from file://.
    """
    if engine not in ENGINE_NAMES:
        raise UsageProblem(
            f"--engine: unknown engine {engine!r} (known: {', '.join(ENGINE_NAMES)})"
        )
    if until == math.inf and max_transitions is None:
        raise UsageProblem("give --until or --max-transitions: a model need not stop by itself")
    if depth is not None and depth < 0:
        raise UsageProblem(f"--depth must be >= 0 (got {depth})")
    folder = out.parent if str(out.parent) else Path(".")
    if not folder.is_dir():
        raise UsageProblem(f"--out {out}: the folder {folder} does not exist")
    wanted = {
        Formalism.both: (False, True),
        Formalism.parallel: (False,),
        Formalism.classic: (True,),
    }[formalism]
    runs: list[SimulationResult] = [
        simulate(
            load_model(model),
            until,
            engine,
            classic,
            max_transitions=max_transitions,
            record_states=True,
        )
        for classic in wanted
    ]
    write_teaching_page(out, *runs, title=f"Teaching view: {model}", depth=depth)
    counts = ", ".join(
        f"{'Classic' if r.coordinator.classic else 'Parallel'} DEVS: "
        f"{len({(e.time, e.micro) for e in r.schedule or ()})} instants"
        for r in runs
    )
    typer.echo(f"wrote {out} ({counts})")


app.command()(teach)
