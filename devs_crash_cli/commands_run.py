"""Commands ``demo``, ``run``, ``validate``, ``vehicles`` and ``maps``."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Any

import typer

from atomic_models import load_catalog
from coupled_models import DEMO_SCENARIO, load_scenario, parse_value, run_scenario, write_run
from devs_crash import ENGINES, JsonLinesWriter
from maps import OPEN_ROAD, list_maps, load_map

from .app import UsageProblem, app
from .checks import FRAME_BYTES, FRAME_LIMIT, check_size, distinct, input_file, output_file

# Each command is a plain function registered after it with ``app.command()(f)``, not
# decorated: mutmut never mutates a decorated function (see ``app.py``).
__all__ = ["check_frames", "frame_count", "overlap_warnings", "parse_sets", "summary_lines"]

EngineOpt = Annotated[str, typer.Option("--engine", "-e", help="simpy (default) or reference.")]
ScheduleOpt = Annotated[
    Path | None,
    typer.Option(
        "--schedule",
        help="Also stream the DEVS event schedule as JSON Lines here (PATH.part while running).",
    ),
]
YesOpt = Annotated[
    bool, typer.Option("--yes", "-y", help="Run even if the run would write very many frames.")
]
SetOpt = Annotated[
    list[str] | None,
    typer.Option(
        "--set", "-s", help="Override a scenario key, e.g. vehicles.gv80.speed_kmh=70 (repeatable)."
    ),
]


def parse_sets(sets: list[str] | None) -> dict[str, Any]:
    """``["a.b=1", …]`` → ``{"a.b": 1, …}`` with TOML-typed values."""
    out: dict[str, Any] = {}
    for item in sets or []:
        key, eq, value = item.partition("=")
        if not eq or not key.strip():
            raise UsageProblem(f"--set {item!r}: expected KEY=VALUE, e.g. vehicles.gv80.speed=20")
        out[key.strip()] = parse_value(value.strip())
    return out


def _engine(name: str) -> str:
    if name not in ENGINES:
        raise UsageProblem(f"--engine: unknown engine {name!r} (known: {', '.join(ENGINES)})")
    return name


def frame_count(until: float, sample_interval: float) -> int:
    """Frames a run writes: one per ``sample_interval`` up to ``until`` (0: events only, ~0)."""
    return 0 if sample_interval <= 0 else int(until / sample_interval) + 1


def check_frames(scenario: Any, yes: bool) -> None:
    """Refuse a run whose frames would fill the memory (``until / sample_interval``), unless ``yes``.

    Raises:
        UsageProblem: more than ``FRAME_LIMIT`` frames without ``--yes``.
    """
    n = frame_count(scenario.until, scenario.sample_interval)
    check_size(
        f"frames (scenario.until / scenario.sample_interval = {scenario.until:g} / "
        f"{scenario.sample_interval:g})",
        n,
        FRAME_LIMIT,
        FRAME_BYTES * max(1, len(scenario.vehicles) + _flow_size(scenario)),
        yes,
        "raise scenario.sample_interval or lower scenario.until",
    )


def _flow_size(scenario: Any) -> int:
    """How many road users the scenario's sources make in all (each may be in a frame)."""
    return sum(len(src.arrivals(scenario.until)) for src in getattr(scenario, "sources", ()))


def overlap_warnings(run: dict[str, Any]) -> list[str]:
    """Warnings for vehicles that touch at the run's first instant (they start on top of each other)."""
    frames = run["crash_param"]
    t0 = frames[0]["t"] if frames else 0.0
    pairs = sorted(
        {tuple(sorted(v["ID"] for v in c["vehicles"])) for c in run["collisions"] if c["t"] <= t0}
    )
    return [
        f"warning: {a} and {b} touch at t = {t0:g} s: they start on top of each other "
        f"(check their routes and vehicles.{a}.start / vehicles.{b}.start)"
        for a, b in pairs
    ]


def summary_lines(run: dict[str, Any]) -> list[str]:
    """A few human lines about a run file."""
    sc = run["scenario"]
    names = ", ".join(f"{v['ID']} ({v['name']})" for v in run["initial_param"])
    lines = [
        f"scenario {sc['name']} on map {run['map']['name']}: {names}; "
        f"{run['summary']['transitions']} transitions on the {sc['engine']} engine"
    ]
    collisions = run["collisions"]
    if not collisions:
        lines.append(f"no collision in {sc['until']:g} s")
    for k, c in enumerate(collisions):
        a, b = c["vehicles"]
        head = "COLLISION" if k == 0 else f"impact {k + 1} of {len(collisions)}"
        lines.append(
            f"{head} at t = {c['t']:.3f} s at ({c['x']:.2f}, {c['y']:.2f}) m: "
            f"{a['ID']} hit at {a['point']} {a['point_name']}, "
            f"{b['ID']} at {b['point']} {b['point_name']}"
        )
        if c["impact"] is not None:
            lines.append(
                f"  delta-V {a['ID']} {a['delta_v_kmh']:.1f} km/h, {b['ID']} "
                f"{b['delta_v_kmh']:.1f} km/h; energy lost {c['impact']['energy_lost'] / 1000:.1f} kJ; "
                f"PDOF {a['pdof_clock']} / {b['pdof_clock']} o'clock"
            )
    summary = run["summary"]
    if summary.get("predicted_t") is not None:
        lines.append(
            f"  predictable from t = {summary['predicted_t']:.2f} s (a constant-motion forecast "
            f"says they collide); first safety warning at t = {summary['first_warning_t']:.2f} s"
        )
    elif summary.get("first_warning_t") is not None:
        lines.append(
            f"  first safety warning (TTC, PET or DRAC) at t = {summary['first_warning_t']:.2f} s"
        )
    for r in run["rest"]:
        lines.append(
            f"  {r['ID']} comes to rest at t = {r['t']:.2f} s at ({r['x']:.1f}, {r['y']:.1f}) m"
        )
    return lines


def _run_and_write(
    scenario_path: Any,
    sets: dict[str, Any],
    output: Path,
    engine: str,
    schedule: Path | None,
    yes: bool = False,
) -> None:
    _engine(engine)
    inputs = [("SCENARIO", Path(scenario_path))] if isinstance(scenario_path, Path) else []
    if inputs:
        input_file("scenario file", inputs[0][1])
    output_file("--output", output)
    if schedule is not None:
        output_file("--schedule", schedule)
    part = None if schedule is None else schedule.with_name(schedule.name + ".part")
    distinct([*inputs, ("--output", output), ("--schedule", schedule), ("--schedule", part)])
    scenario = load_scenario(scenario_path, sets)
    check_frames(scenario, yes)
    if schedule is None:
        run = run_scenario(scenario, engine=engine)
    else:
        assert part is not None
        writer: JsonLinesWriter | None = None
        try:  # the writer made inside: an interrupt while it opens PATH.part removes it too
            writer = JsonLinesWriter(schedule, scenario.name)
            run = run_scenario(scenario, engine=engine, observers=[writer])
        except (KeyboardInterrupt, SystemExit):  # an interrupt leaves no partial file
            if writer is not None:
                writer.close(complete=False)
            part.unlink(missing_ok=True)
            raise
        except BaseException:
            if writer is not None:  # a crash keeps PATH.part's whole lines to inspect
                writer.close(complete=False)
            raise
        writer.close()
    write_run(run, output)
    for line in summary_lines(run):
        typer.echo(line)
    for line in overlap_warnings(run):
        typer.echo(line, err=True)
    if schedule is not None:
        typer.echo(f"wrote {schedule}")
    typer.echo(f"wrote {output}")


def demo(
    output: Annotated[Path, typer.Option("--output", "-o", help="Run file to write.")] = Path(
        "demo_run.json"
    ),
    engine: EngineOpt = "simpy",
    sets: SetOpt = None,
    schedule: ScheduleOpt = None,
    yes: YesOpt = False,
) -> None:
    """Run the paper's intersection crash (no files needed) and write its run file."""
    _run_and_write(DEMO_SCENARIO, parse_sets(sets), output, engine, schedule, yes)


app.command()(demo)


def run(
    scenario: Annotated[Path, typer.Argument(help="Scenario file (TOML).")],
    output: Annotated[Path, typer.Option("--output", "-o", help="Run file to write.")] = Path(
        "run.json"
    ),
    engine: EngineOpt = "simpy",
    sets: SetOpt = None,
    schedule: ScheduleOpt = None,
    yes: YesOpt = False,
) -> None:
    """Simulate a scenario file and write the run file (the paper's JSON)."""
    _run_and_write(scenario, parse_sets(sets), output, engine, schedule, yes)


app.command()(run)


def validate(
    path: Annotated[
        Path, typer.Argument(help="A scenario (.toml), map (.txt) or run file (.json).")
    ],
) -> None:
    """Check a scenario, map or run file; exit 2 with the broken rule if it is bad."""
    input_file("file", path)
    if path.suffix == ".toml":
        sc = load_scenario(path)
        typer.echo(
            f"{path}: scenario {sc.name!r} is valid ({len(sc.vehicles)} vehicles, map {sc.map})"
        )
    elif path.suffix == ".txt":
        m = load_map(path)
        typer.echo(
            f"{path}: map {m.name!r} is valid ({m.rows} x {m.cols} cells, {len(m.routes)} routes)"
        )
    elif path.suffix in (".json", ".jsonl"):
        from coupled_models.runfile import validate_run_file

        kind = validate_run_file(path)
        typer.echo(f"{path}: valid {kind}")
    else:
        raise UsageProblem(
            f"{path}: cannot tell what it is from the suffix {path.suffix!r} "
            f"(.toml scenario, .txt map, .json run file or schedule)"
        )


app.command()(validate)


def vehicles(
    vehicle_id: Annotated[str | None, typer.Argument(help="Show one vehicle.")] = None,
    catalog: Annotated[Path | None, typer.Option(help="A catalog CSV of your own.")] = None,
) -> None:
    """List the vehicle repository (or show one vehicle)."""
    cat = load_catalog(catalog)
    if vehicle_id is not None:
        if vehicle_id not in cat:
            raise UsageProblem(
                f"unknown vehicle {vehicle_id!r} (catalog: {', '.join(sorted(cat))})"
            )
        spec = cat[vehicle_id]
        import attrs

        for f in attrs.fields(type(spec)):
            typer.echo(f"{f.name:18} {getattr(spec, f.name)}")
        return
    typer.echo(f"{'id':22} {'class':11} {'mass kg':>8} {'L m':>6} {'W m':>6}  name")
    for spec in cat.values():
        typer.echo(
            f"{spec.id:22} {spec.vehicle_class:11} {spec.mass_kg:8.0f} {spec.length_m:6.3f} "
            f"{spec.width_m:6.3f}  {spec.name}"
        )


app.command()(vehicles)


def maps_command(name: Annotated[str | None, typer.Argument(help="Show one map.")] = None) -> None:
    """List the map repository (or show one map's routes, lights and stop lines)."""
    if name is None:
        for n in list_maps():
            m = load_map(n)
            typer.echo(
                f"{n:20} {m.cols * m.cell_size:g} x {m.rows * m.cell_size:g} m  "
                f"routes: {', '.join(sorted(m.routes))}"
            )
        m = load_map(OPEN_ROAD)
        typer.echo(
            f"{OPEN_ROAD:20} {m.cols * m.cell_size:g} x {m.rows * m.cell_size:g} m  "
            "built in, all road: vehicles start at x, y, heading (no routes)"
        )
        return
    m = load_map(name)
    typer.echo(
        json.dumps(
            {
                "name": m.name,
                "cell_size": m.cell_size,
                "rows": m.rows,
                "cols": m.cols,
                "routes": {k: [list(p) for p in v] for k, v in m.routes.items()},
                "lights": m.lights,
                "stops": m.stops,
            },
            indent=2,
            sort_keys=True,
        )
    )


app.command(name="maps")(maps_command)
