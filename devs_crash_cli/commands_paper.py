"""Command ``paper``: reproduce the paper's Tables 5 and 6 row by row (and plot Fig. 7c/d)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Any

import typer

from coupled_models import run_scenario
from coupled_models.paper import TABLES, reproduce, row_scenario
from devs_crash import ENGINES

from .app import UsageProblem, app
from .checks import output_file

# Each command is a plain function registered after it with ``app.command()(f)``, not
# decorated: mutmut never mutates a decorated function (see ``app.py``).
__all__ = ["table_lines"]


def _yes_no(flag: bool) -> str:
    return "True" if flag else "False"


def table_lines(rows: list[dict[str, Any]]) -> list[str]:
    """Human lines for ``reproduce`` rows: inputs, the paper's status and ours.

    Args:
        rows: dicts as :func:`coupled_models.paper.run_row` returns them.

    Returns:
        A header line, then one line per row (``MISMATCH`` marks a row that differs).
    """
    lines = [
        f"{'table':>5} {'row':>3}  {'GV80 km/h':>9} {'a m/s2':>6}  {'Morning km/h':>12} "
        f"{'a m/s2':>6}  {'paper':>5} {'ours':>5}  {'t s':>7} {'min gap m':>9}  crash points"
    ]
    for r in rows:
        i = r["inputs"]
        points = (
            ", ".join(
                f"{vid} {p['point']} {p['point_name']}" for vid, p in r["crash_points"].items()
            )
            if r["crash_points"]
            else "-"
        )
        t = f"{r['collision_t']:7.3f}" if r["collision_t"] is not None else f"{'-':>7}"
        lines.append(
            f"{r['table']:>5} {r['row']:>3}  {i['gv80_speed_kmh']:9.0f} {i['gv80_acceleration']:6.2f}  "
            f"{i['morning_speed_kmh']:12.0f} {i['morning_acceleration']:6.2f}  "
            f"{_yes_no(r['paper_status']):>5} {_yes_no(r['status']):>5}  {t} "
            f"{r['min_gap']:9.3f}  {points}" + ("" if r["match"] else "  MISMATCH")
        )
    return lines


def _plot_gap(
    table: int, rows: list[dict[str, Any]], engine: str, detector: str | None, out: Path
) -> None:
    """Fig. 7c/d: the gap series of the table's collision row and of its closest miss."""
    from animation.plots import plot_gap

    hits = [r for r in rows if r["paper_status"]]
    misses = sorted(
        (r for r in rows if not r["paper_status"]), key=lambda r: (r["min_gap"], r["row"])
    )
    chosen = hits[:1] + misses[:1]
    runs = [
        (
            f"Table {table} row {r['row']}",
            run_scenario(row_scenario(table, r["row"], detector), engine=engine),
        )
        for r in chosen
    ]
    plot_gap(runs, out)


def paper(
    table: Annotated[
        int | None, typer.Option("--table", "-t", help="5 or 6 (default: both tables).")
    ] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print the rows as JSON.")] = False,
    engine: Annotated[
        str, typer.Option("--engine", "-e", help="simpy (default) or reference.")
    ] = "simpy",
    detector: Annotated[
        str | None,
        typer.Option(
            "--detector", help="sat (true rectangles, default) or paper (centres within 1 m)."
        ),
    ] = None,
    gap: Annotated[
        Path | None,
        typer.Option(
            "--gap", help="Write the gap-versus-time figure (Fig. 7c/d) of one table to this PNG."
        ),
    ] = None,
) -> None:
    """Reproduce the paper's Tables 5 and 6: exit 0 if every row's collision status matches, else 1."""
    if table is not None and table not in TABLES:
        raise UsageProblem(f"--table must be 5 or 6 (got {table})")
    if engine not in ENGINES:
        raise UsageProblem(f"--engine: unknown engine {engine!r} (known: {', '.join(ENGINES)})")
    if detector is not None and detector not in ("sat", "paper"):
        raise UsageProblem(f"--detector must be 'sat' or 'paper' (got {detector!r})")
    if gap is not None:
        if table is None:
            raise UsageProblem("--gap plots one table: give --table 5 or --table 6 as well")
        output_file("--gap", gap, (".png",))
    tables = [table] if table is not None else sorted(TABLES)
    rows = [r for t in tables for r in reproduce(t, engine, detector)]
    bad = [r for r in rows if not r["match"]]
    if as_json:
        typer.echo(
            json.dumps({"rows": rows, "match": not bad, "engine": engine}, indent=2, sort_keys=True)
        )
    else:
        for line in table_lines(rows):
            typer.echo(line)
        typer.echo(
            f"all {len(rows)} rows match the paper"
            if not bad
            else f"{len(bad)} of {len(rows)} rows differ from the paper: "
            + ", ".join(f"Table {r['table']} row {r['row']}" for r in bad)
        )
    if gap is not None and table is not None:
        _plot_gap(table, rows, engine, detector, gap)
        if not as_json:
            typer.echo(f"wrote {gap}")
    if bad:
        # Not typer.Exit(1): with standalone_mode=False click *returns* that code, and
        # app.main() does not look at the return value, so the 1 would be lost.
        raise SystemExit(1)


app.command()(paper)
