"""Command ``ncap``: run Euro NCAP AEB test matrices (CCRs, CCRm, CCRb, CCFtap; CPNA, CPFA, CBNA)."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Annotated, Any

import typer

import coupled_models
from coupled_models import run_scenario
from coupled_models.scenario_file import load_scenario

from .app import UsageProblem, app
from .ncap_tap import run_ccftap, tap_lines
from .ncap_vru import VRU_MATRICES, run_vru_matrix, vru_table_lines

# Each command is a plain function registered after it with ``app.command()(f)``, not
# decorated: mutmut never mutates a decorated function (see ``app.py``).
__all__ = ["MATRICES", "closed_form_closing_kmh", "matrix_points", "run_matrix", "table_lines"]

START_TTC = 4.0
"""The VUT starts this TTC (s) behind the GVT in CCRs and CCRm (the protocol asks >= 4 s)."""

MATRICES: dict[str, dict[str, Any]] = {
    "ccrs": {"vut_kmh": tuple(range(10, 55, 5)), "gvt_kmh": 0.0},
    "ccrm": {"vut_kmh": tuple(range(30, 85, 5)), "gvt_kmh": 20.0},
    "ccrb": {
        "vut_kmh": (50,),
        "gvt_kmh": 50.0,
        "cases": ((12.0, 2.0), (12.0, 6.0), (40.0, 2.0), (40.0, 6.0)),
    },
}
"""The test matrices at 100 % overlap, after the Euro NCAP AEB Car-to-Car test protocol v3.0.2
(speeds in km/h; CCRb cases are (headway m, GVT deceleration m/s²))."""


def matrix_points(kind: str) -> list[dict[str, float]]:
    """The matrix's points: ``vut_kmh``, ``gvt_kmh``, ``headway`` (m), ``decel`` (m/s², 0: none)."""
    m = MATRICES[kind]
    if kind == "ccrb":
        return [{"vut_kmh": 50.0, "gvt_kmh": 50.0, "headway": h, "decel": d} for h, d in m["cases"]]
    return [
        {
            "vut_kmh": float(v),
            "gvt_kmh": m["gvt_kmh"],
            "headway": (v - m["gvt_kmh"]) / 3.6 * START_TTC,
            "decel": 0.0,
        }
        for v in m["vut_kmh"]
    ]


def closed_form_closing_kmh(point: dict[str, float]) -> float:
    """Closing speed at impact (km/h) when the VUT keeps its speed, in closed form.

    With a GVT that keeps its speed it is the initial closing speed. A GVT braking at
    ``d`` from t = 0 at the common speed ``v``: the gap closes by ``d t²/2`` until the GVT
    stops at ``v/d`` (impact at ``√(2h/d)`` if that comes first, closing speed ``d t``),
    then the VUT covers the rest at ``v`` and hits a stationary GVT.
    """
    v, vg = point["vut_kmh"] / 3.6, point["gvt_kmh"] / 3.6
    d, h = point["decel"], point["headway"]
    if d == 0:
        return (v - vg) * 3.6
    t = math.sqrt(2 * h / d)
    return (d * t if t < vg / d else v) * 3.6


def scenario_path(kind: str, aeb: bool) -> Path:
    """The packaged TOML file of the matrix ``kind`` (``coupled_models/scenarios/ncap``).

    They sit apart from the shipped scenarios because the AEB ones have no OpenSCENARIO
    export (every file in ``coupled_models/scenarios`` must export).
    """
    folder = Path(coupled_models.__file__).parent / "scenarios" / "ncap"
    return folder / f"ncap_{kind}{'_aeb' if aeb else ''}.toml"


def run_matrix(
    kind: str, aeb: bool, path: Path | None = None, engine: str = "simpy"
) -> list[dict[str, Any]]:
    """Run every point of a matrix; one row each: the point, the impact or ``avoided``.

    Args:
        kind: ``"ccrs"``, ``"ccrm"`` or ``"ccrb"``.
        aeb: the VUT with the ``aeb`` behaviour (its file's parameters) or without.
        path: another scenario file with vehicles ``vut`` and ``gvt`` (default: packaged).
        engine: the engine's name.

    Returns:
        Rows with the point's fields, ``aeb``, ``avoided``, ``t`` (s), ``vut_impact_kmh``,
        ``closing_kmh`` (VUT minus GVT speed at impact) and ``closed_form_kmh`` (without AEB).
    """
    path = path or scenario_path(kind, aeb)
    base = load_scenario(path)
    setups = {v.id: v for v in base.vehicles}
    if set(setups) != {"vut", "gvt"}:
        raise UsageProblem(f"{path}: an NCAP scenario has vehicles 'vut' and 'gvt'")
    gvt_start = setups["gvt"].start
    half = (setups["vut"].spec.length_m + setups["gvt"].spec.length_m) / 2
    rows = []
    for point in matrix_points(kind):
        overrides: dict[str, Any] = {
            "vehicles.vut.speed_kmh": point["vut_kmh"],
            "vehicles.gvt.speed_kmh": point["gvt_kmh"],
            "vehicles.vut.start": gvt_start - half - point["headway"],
        }
        if point["decel"]:
            overrides["vehicles.gvt.deceleration"] = point["decel"]
        run = run_scenario(
            load_scenario(path, overrides), engine=engine, frames=False, safety=False
        )
        c = run["collision"]
        row: dict[str, Any] = {**point, "kind": kind, "aeb": aeb, "avoided": c is None}
        row["closed_form_kmh"] = closed_form_closing_kmh(point)
        if c is None:
            row.update(t=None, vut_impact_kmh=None, closing_kmh=None)
        else:
            speeds = {v["ID"]: v["speed"] for v in c["vehicles"]}
            row.update(
                t=c["t"],
                vut_impact_kmh=speeds["vut"] * 3.6,
                closing_kmh=(speeds["vut"] - speeds["gvt"]) * 3.6,
            )
        rows.append(row)
    return rows


def table_lines(rows: list[dict[str, Any]]) -> list[str]:
    """Human lines: the point, then ``avoided`` or the impact time and speeds."""
    lines = [
        f"{'test':<5} {'AEB':<3} {'VUT km/h':>8} {'GVT km/h':>8} {'gap m':>6} {'GVT b':>5}  "
        f"{'t s':>6} {'VUT at impact':>13} {'closing':>8} {'closed form':>11}"
    ]
    for r in rows:
        head = (
            f"{r['kind']:<5} {'on' if r['aeb'] else 'off':<3} {r['vut_kmh']:8.0f} "
            f"{r['gvt_kmh']:8.0f} {r['headway']:6.1f} {r['decel']:5.0f}  "
        )
        cf = f"{r['closed_form_kmh']:11.1f}"
        if r["avoided"]:
            lines.append(head + f"{'-':>6} {'avoided':>13} {'-':>8} {cf}")
        else:
            lines.append(
                head + f"{r['t']:6.3f} {r['vut_impact_kmh']:13.1f} {r['closing_kmh']:8.1f} {cf}"
            )
    return lines


def ncap(
    tests: Annotated[
        list[str] | None,
        typer.Argument(
            help="ccrs, ccrm, ccrb (car-to-car), cpna, cpfa, cbna (pedestrian, bicyclist), "
            "ccftap (turn across path); default: the three car-to-car rear tests."
        ),
    ] = None,
    aeb: Annotated[
        bool,
        typer.Option(
            "--aeb/--no-aeb",
            help="The VUT with AEB or without (ccftap: its driver yields by gap acceptance).",
        ),
    ] = False,
    scenario: Annotated[
        Path | None,
        typer.Option(
            "--scenario",
            help="Your own file with vehicles vut and gvt (a VRU test: vut and road_users.vru); "
            "one test only.",
        ),
    ] = None,
    engine: Annotated[str, typer.Option("--engine", help="simpy or reference.")] = "simpy",
    as_json: Annotated[bool, typer.Option("--json", help="Rows as JSON, sorted keys.")] = False,
) -> None:
    """Run Euro NCAP AEB test matrices; tabulate impact speed, or avoided.

    Car-to-car rear (CCRs / CCRm / CCRb), vulnerable road users (CPNA, CPFA: an adult
    pedestrian crossing from the near or far side; CBNA: a bicyclist from the near side),
    and CCFtap (the VUT turns left across the oncoming GVT's path; with ``--aeb`` its driver
    yields by gap acceptance, critical gap 4.1 s). The no-AEB CCR and VRU rows carry the
    closed-form impact speed beside the simulated one.
    """
    kinds = tests or ["ccrs", "ccrm", "ccrb"]
    known = [*MATRICES, *VRU_MATRICES, "ccftap"]
    for k in kinds:
        if k not in known:
            raise UsageProblem(f"ncap: unknown test {k!r} (known: {', '.join(known)})")
    if scenario is not None and len(kinds) != 1:
        raise UsageProblem("ncap: --scenario goes with exactly one test")
    car = [r for k in kinds if k in MATRICES for r in run_matrix(k, aeb, scenario, engine)]
    vru = [r for k in kinds if k in VRU_MATRICES for r in run_vru_matrix(k, aeb, scenario, engine)]
    tap = run_ccftap(aeb, scenario, engine) if "ccftap" in kinds else []
    if as_json:
        typer.echo(json.dumps(car + vru + tap, sort_keys=True, indent=1))
        return
    lines = (
        (table_lines(car) if car else [])
        + (vru_table_lines(vru) if vru else [])
        + (tap_lines(tap) if tap else [])
    )
    for line in lines:
        typer.echo(line)


app.command()(ncap)
