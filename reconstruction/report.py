"""The reconstruction report: a JSON value (with its JSON Schema beside this file), read and written."""

from __future__ import annotations

import json
import math
from importlib.resources import files
from typing import Any

import jsonschema
import numpy as np

from maps import Code, MapError

from .case import Case
from .errors import CaseError
from .evidence import residual_rows
from .fit import REPRODUCED, Fit
from .region import Region

__all__ = [
    "FORMAT",
    "REPRODUCED",
    "SCHEMA_VERSION",
    "build_report",
    "dumps",
    "report_schema",
    "scene_warnings",
    "validate_report",
]

FORMAT = "devs-crash-reconstruction"
SCHEMA_VERSION = 2

G = 9.80665
"""Standard gravity (m/s²)."""

_UNITS = {
    "speed_kmh": "km/h",
    "offset": "m",
    "restitution": "1",
    "friction": "1",
    "road_friction": "1",
}


def report_schema() -> dict[str, Any]:
    """The report's JSON Schema (``reconstruction.schema.json`` beside this module)."""
    text = files(__package__).joinpath("reconstruction.schema.json").read_text(encoding="utf-8")
    schema: dict[str, Any] = json.loads(text)
    return schema


def validate_report(report: dict[str, Any]) -> None:
    """Check a report against its schema.

    Raises:
        CaseError: the first schema violation, with its JSON path.
    """
    try:
        jsonschema.validate(report, report_schema())
    except jsonschema.ValidationError as exc:
        where = "/".join(str(p) for p in exc.absolute_path) or "(top)"
        raise CaseError("<report>", where, exc.message) from None


def scene_warnings(case: Case) -> list[str]:
    """Evidence no real crash leaves: a rest position outside the map or inside a building."""
    grid = case.scene.grid()
    out = []
    for r in case.evidence.rest:
        try:
            code = grid.code_at(r.x, r.y)
        except MapError:
            out.append(
                f"evidence.rest.{r.vehicle}: ({r.x:g}, {r.y:g}) m is outside map {grid.name}"
            )
            continue
        if code == Code.BUILDING:
            out.append(
                f"evidence.rest.{r.vehicle}: ({r.x:g}, {r.y:g}) m lies inside a building of map "
                f"{grid.name}; a car cannot come to rest there (and buildings are not barriers "
                "in the simulator yet): check the evidence"
            )
    return out


def _finite(v: float) -> float:
    return round(float(v), 6) if math.isfinite(v) else 0.0


def _interval(estimate: float, values: Any, level: float) -> dict[str, float]:
    tail = 100.0 * (1.0 - level) / 2.0
    if values is None or len(values) == 0:
        return {"estimate": _finite(estimate)}
    return {
        "estimate": _finite(estimate),
        "low": _finite(float(np.percentile(values, tail))),
        "high": _finite(float(np.percentile(values, 100.0 - tail))),
    }


def _speeds(case: Case, best: Fit, region: Region | None) -> dict[str, Any]:
    names = [u.name for u in case.unknowns]
    values = case.values(best.x)
    out = {}
    for vid in case.vehicle_ids:
        key = f"vehicles.{vid}.speed_kmh"
        draws = None
        if region is not None and key in names:
            draws = np.asarray(region.samples)[:, names.index(key)]
        out[vid] = _interval(values[key], draws, case.confidence) | {"solved": key in names}
    return out


def _skid(case: Case, best: Fit, region: Region | None) -> list[dict[str, Any]]:
    """Speed when braking began, from a pre-impact skid: v0² = v² + 2 μ g L (locked wheels)."""
    names = [u.name for u in case.unknowns]
    out = []
    for s in case.evidence.skid:
        values = case.values(best.x)
        v = values[f"vehicles.{s.vehicle}.speed_kmh"] / 3.6
        mu = values["impact.road_friction"]
        est = math.sqrt(v * v + 2 * mu * G * s.length) * 3.6
        draws = None
        if region is not None:
            xs = np.asarray(region.samples)
            rng = np.random.default_rng([case.seed, 1 << 20])
            key, muk = f"vehicles.{s.vehicle}.speed_kmh", "impact.road_friction"
            vd = xs[:, names.index(key)] / 3.6 if key in names else np.full(len(xs), v)
            md = xs[:, names.index(muk)] if muk in names else np.full(len(xs), mu)
            length = np.maximum(0.0, s.length + s.sigma * rng.standard_normal(len(xs)))
            draws = np.sqrt(vd * vd + 2 * md * G * length) * 3.6
        out.append(
            {"vehicle": s.vehicle, "length": s.length, "sigma": s.sigma}
            | {"speed_kmh_at_braking": _interval(est, draws, case.confidence)}
        )
    return out


def build_report(
    case: Case, best: Fit, region: Region | None, run: dict[str, Any], run_path: str | None
) -> dict[str, Any]:
    """The report of a reconstruction (docs/guides/reconstruction.md describes every key).

    Args:
        case: the case.
        best: the best fit.
        region: its Monte Carlo region (``None``: none was asked for).
        run: the best fit's run file (from the full simulator).
        run_path: where that run file was written (``None``: not written).
    """
    rows = residual_rows(case.evidence, run)
    for row in rows:
        for k in ("measured", "predicted", "residual", "normalised", "sigma"):
            if row[k] is not None:
                row[k] = _finite(row[k])
    worst = max(rows, key=lambda r: abs(r["normalised"]))
    reproduced = abs(worst["normalised"]) <= REPRODUCED
    verdict = (
        f"every evidence item within {REPRODUCED:g} sigma (worst {worst['name']}: "
        f"{worst['normalised']:+.2f} sigma)"
        if reproduced
        else f"NOT reproduced: the best candidate leaves {worst['name']} at "
        f"{worst['normalised']:+.2f} sigma (measured {worst['measured']:g}, best "
        f"{worst['predicted'] if worst['predicted'] is not None else 'none'})"
    )
    unknowns = []
    for i, u in enumerate(case.unknowns):
        item: dict[str, Any] = {
            "name": u.name,
            "unit": _UNITS[u.name.rsplit(".", 1)[-1]],
            "low_bound": u.low,
            "high_bound": u.high,
            "estimate": _finite(best.x[i]),
            "at_bound": bool(min(best.x[i] - u.low, u.high - best.x[i]) <= 1e-6 * (u.high - u.low)),
        }
        if region is not None:
            item["region"] = {
                "low": _finite(region.low[i]),
                "high": _finite(region.high[i]),
                "mean": _finite(region.mean[i]),
                "std": _finite(region.std[i]),
            }
        unknowns.append(item)
    collisions = run["collisions"]
    return {
        "format": FORMAT,
        "schema_version": SCHEMA_VERSION,
        "case": {
            "name": case.name,
            "source": case.source,
            "time": case.time,
            "reference": list(case.reference),
            "samples": 0 if region is None else len(region.samples),
            "seed": case.seed,
            "confidence": case.confidence,
        },
        "unknowns": unknowns,
        "impact_speeds_kmh": _speeds(case, best, region),
        "evidence": rows,
        "fit": {
            "cost": _finite(best.cost),
            "evaluations": best.evaluations,
            "reproduced": reproduced,
            "verdict": verdict,
        },
        "region": None
        if region is None
        else {
            "level": region.level,
            "covariance": [[_finite(v) for v in row] for row in region.covariance],
            "draws": [[_finite(v) for v in row] for row in region.samples],
            "costs": [_finite(c) for c in region.costs],
            "ess": _finite(region.ess),
            "evaluations": region.evaluations,
            "temperature": region.temperature,
        },
        "skid": _skid(case, best, region),
        "best_run": {
            "path": run_path,
            "impacts": len(collisions),
            "delta_v_kmh": {
                v["ID"]: _finite(v["delta_v_kmh"])
                for v in (collisions[0]["vehicles"] if collisions else [])
            },
        },
        "warnings": scene_warnings(case),
    }


def dumps(report: dict[str, Any]) -> str:
    """The report as JSON text: sorted keys, two-space indent (byte-identical for the same report)."""
    return json.dumps(report, indent=2, sort_keys=True) + "\n"
