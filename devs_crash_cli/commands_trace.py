"""Command ``trace``: simulate any model ``module:factory`` and print it transition by transition."""

from __future__ import annotations

import importlib
import math
import sys
from pathlib import Path
from typing import Annotated, Any

import typer

from devs_crash import ENGINE_NAMES, Model, simulate

from .app import UsageProblem, app

# Each command is a plain function registered after it with ``app.command()(f)``, not
# decorated: mutmut never mutates a decorated function (see ``app.py``).
__all__ = ["load_model", "trace"]


def load_model(spec: str) -> Model:
    """The model named by ``module:factory`` (a Model, or a callable that returns one).

    ``module`` is imported from the current directory first (``examples.gpt:GPT`` works
    from the repository), then from the usual import path; ``factory`` may be dotted. A
    model class whose constructor needs a name gets its own name in lower case
    (``examples.traffic_light:Light`` is ``Light("light")``).

    Raises:
        UsageProblem: a malformed spec, a missing module or name, or something that does
            not give a model.
    """
    module_name, colon, attr = spec.partition(":")
    if not colon or not module_name or not attr:
        raise UsageProblem(f"{spec!r}: expected MODULE:FACTORY, e.g. examples.gpt:GPT")
    cwd = str(Path.cwd())
    if cwd not in sys.path:
        sys.path.insert(0, cwd)
    try:
        found: Any = importlib.import_module(module_name)
    except ModuleNotFoundError as exc:
        raise UsageProblem(f"{spec!r}: no module {exc.name!r} to import") from None
    for part in attr.split("."):
        if not hasattr(found, part):
            raise UsageProblem(f"{spec!r}: module {module_name!r} has no {attr!r}")
        found = getattr(found, part)
    model = found
    if callable(found) and not isinstance(found, Model):
        try:
            model = found()
        except TypeError as exc:
            if not (isinstance(found, type) and issubclass(found, Model)):
                raise UsageProblem(f"{spec!r}: calling {attr}() failed: {exc}") from None
            model = found(found.__name__.lower())
    if not isinstance(model, Model):
        raise UsageProblem(
            f"{spec!r}: {attr} must be a model or make one when called without arguments "
            f"(got {type(model).__name__})"
        )
    return model


def trace(
    model: Annotated[str, typer.Argument(help="MODULE:FACTORY, e.g. examples.gpt:GPT.")],
    until: Annotated[
        float, typer.Option("--until", "-u", help="Simulated end time (s).")
    ] = math.inf,
    engine: Annotated[
        str, typer.Option("--engine", "-e", help=f"One of {', '.join(ENGINE_NAMES)}.")
    ] = "simpy",
    classic: Annotated[bool, typer.Option("--classic", help="Classic DEVS (select).")] = False,
    max_transitions: Annotated[
        int | None, typer.Option("--max-transitions", help="Stop after this many transitions.")
    ] = None,
) -> None:
    """Simulate a model and print every transition: time, model, kind, e, input, output, state, next."""
    if engine not in ENGINE_NAMES:
        raise UsageProblem(
            f"--engine: unknown engine {engine!r} (known: {', '.join(ENGINE_NAMES)})"
        )
    if until == math.inf and max_transitions is None:
        raise UsageProblem("give --until or --max-transitions: a model need not stop by itself")
    simulate(load_model(model), until, engine, classic, max_transitions=max_transitions, trace=True)


app.command()(trace)
