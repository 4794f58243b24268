"""Reconstruction: the speed of one case (4 unknowns, 200 draws) and the round-trip calibration.

Usage::

    python -m benchmarks.reconstruct speed [--samples 200] [--workers 2]
    python -m benchmarks.reconstruct roundtrip [--cases 200] [--samples 100] [--workers 2]
                                              [--out roundtrip.jsonl]
    python -m benchmarks.reconstruct table [--out roundtrip.jsonl]
    python -m benchmarks.reconstruct roundtrip --refine OLD.jsonl --out NEW.jsonl

``speed`` times ``reconstruction.reconstruct`` on the paper demo's case with four unknowns
(both impact speeds, the GV80's offset, the restitution) and the region's draws on the
process pool.

``roundtrip`` makes ``--cases`` random forward runs on the paper intersection (a random
pair of crossing routes, so the impact angle is the routes' — 90° on the straight crossings,
others on the turning routes —; impact speeds uniform in 20–100 km/h; a random offset, i.e. a
random point of impact on the struck car), takes their rest positions and reconstructs the
two speeds and the offset twice: from the exact rest positions (no region), and with noise of
sigma ~ U(0.1, 0.5) m on each rest coordinate (and 2° on the headings), stated as the
evidence's sigma, with a ``--samples`` region. It prints the noise-free error and the
calibration tables (``benchmarks.reconstruct_table``): how often the true speed lies in the
reported 90 % interval, overall, per true speed and per noise level. ``table`` prints them
from ``--out`` without running anything. ``--refine OLD.jsonl`` takes each case's fits
(noise-free and noisy) from a run made before the local search (``reconstruction.refine``)
existed and runs only that stage from them: the global stage and its polish are unchanged, so
this gives the same fits as a full run of today's ``fit``; the region is drawn again only
where the noisy fit moved or the old region's effective sample size was below
``region.min_ess`` (else the old record's is kept: today's sampler would draw the same). Each case is
one task on the pool (serial inside); finished cases are appended to ``--out`` as JSON lines,
so a long run can be read while it goes.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import resource
import time
from pathlib import Path
from typing import Any

import numpy as np

from reconstruction import (
    Fit,
    case_from_dict,
    fit,
    monte_carlo,
    reconstruct,
    refine,
    residuals,
    simulate_candidate,
)
from reconstruction.case import Case
from reconstruction.region import min_ess
from sweeps.executors import make_executor

from .reconstruct_table import table

PAIRS = (
    ("west_east", "south_north"),
    ("west_east", "north_south"),
    ("east_west", "south_north"),
    ("east_west", "north_south"),
    ("west_north", "east_west"),
    ("south_west", "west_east"),
)
"""Route pairs of the paper intersection that cross (straight crossings and turning paths)."""

CARS = ("genesis_gv80", "kia_morning", "bmw_320i", "vw_vanagon", "ford_escort")
DEMO_CASE = Path(__file__).resolve().parent.parent / "examples" / "reconstruct_paper_demo.toml"


def _case(
    a: str, b: str, car_a: str, car_b: str, rest: list[dict[str, Any]] | None, sigma: float
) -> Case:
    rest = rest or [
        {"ID": "a", "x": 50.0, "y": 50.0, "steering": 0.0},
        {"ID": "b", "x": 50.0, "y": 50.0, "steering": 0.0},
    ]
    return case_from_dict(
        {
            "case": {"name": "roundtrip", "time": 3.0, "samples": 0},
            "scenario": {"name": "roundtrip", "map": "paper_intersection"},
            "impact": {"restitution": 0.1, "friction": 0.5, "road_friction": 0.7},
            "vehicles": {"a": {"vehicle": car_a, "route": a}, "b": {"vehicle": car_b, "route": b}},
            "unknowns": {
                "vehicles": {
                    "a": {"speed_kmh": [15.0, 110.0], "offset": [-6.0, 6.0]},
                    "b": {"speed_kmh": [15.0, 110.0]},
                }
            },
            "evidence": {
                "rest": {
                    r["ID"]: {
                        "x": r["x"], "y": r["y"], "heading": r["steering"],
                        "sigma": sigma, "heading_sigma": 2.0,
                    }
                    for r in rest
                }
            },
        },
        "<roundtrip>",
    )  # fmt: skip


def forward_run(
    seed: int, k: int
) -> tuple[np.random.Generator, tuple[str, str, str, str], list[float], dict[str, Any]]:
    """Case ``k``'s draw and forward run.

    Returns the generator (it goes on to draw the noise), the routes and cars
    ``(a, b, car_a, car_b)``, the truth (speed a, offset, speed b) and the run.
    """
    rng = np.random.default_rng([seed, k])
    a, b = PAIRS[int(rng.integers(len(PAIRS)))]
    car_a, car_b = (CARS[int(i)] for i in rng.integers(len(CARS), size=2))
    truth = [float(rng.uniform(20, 100)), float(rng.uniform(-4, 4)), float(rng.uniform(20, 100))]
    probe = _case(a, b, car_a, car_b, None, 0.3)
    return rng, (a, b, car_a, car_b), truth, simulate_candidate(probe, probe.values(truth))


def exact_case(seed: int, k: int) -> tuple[Case, list[float], dict[str, Any]]:
    """Case ``k``'s noise-free reconstruction case (sigma 0.05 m), its truth and forward run."""
    _, (a, b, car_a, car_b), truth, run = forward_run(seed, k)
    return _case(a, b, car_a, car_b, run["rest"], 0.05), truth, run


def _old_fit(case: Case, part: dict[str, Any], runs: int) -> Fit:
    """An earlier run's fit of ``case`` (its ``x``), with its residuals recomputed."""
    r = residuals(case, part["x"])
    return Fit(tuple(part["x"]), 0.5 * float(r @ r), tuple(float(v) for v in r), runs)


def _one_case(
    task: tuple[int, int, int, tuple[str, ...], dict[str, Any] | None],
) -> dict[str, Any] | None:
    """Case ``k``: a random forward run and its reconstructions ``parts`` (``None``: no crash).

    ``parts`` holds ``"noisy"`` and/or ``"exact"``; the noise drawn does not depend on them.
    ``known``: the noisy fit of this case from an earlier run (``x``, ``cost``, ``fit_runs``)
    — the fit does not depend on the region's method, so only the region is drawn again.
    With ``known["refine"]`` (the earlier run's whole row), both fits are instead refined
    from the earlier run's (``reconstruction.refine``); the region is drawn again only
    where the noisy fit moved.
    """
    k, seed, samples, parts, known = task
    old = known.get("refine") if known is not None else None
    rng, (a, b, car_a, car_b), truth, run = forward_run(seed, k)
    if not run["collisions"] or len(run["rest"]) < 2:
        return None
    out: dict[str, Any] = {"k": k, "routes": [a, b], "cars": [car_a, car_b], "truth": truth}
    if "exact" in parts:
        t0, c0 = time.perf_counter(), time.process_time()
        exact = _case(a, b, car_a, car_b, run["rest"], 0.05)  # exact_case's, without a re-run
        if old is None:
            best = fit(exact)
        else:
            best = refine(exact, _old_fit(exact, old["exact"], old["exact"]["runs"]))
        out["exact"] = {
            "x": list(best.x),
            "cost": best.cost,
            "runs": best.evaluations,
            "seconds": time.perf_counter() - t0,
            "cpu": time.process_time() - c0,
        }
        if old is not None:
            out["exact"]["refined_from"] = old["exact"]["x"]
    sigma = float(rng.uniform(0.1, 0.5))
    noisy_rest = [
        r | {
            "x": r["x"] + sigma * rng.standard_normal(),
            "y": r["y"] + sigma * rng.standard_normal(),
            "steering": r["steering"] + 2.0 * rng.standard_normal(),
        }
        for r in run["rest"]
    ]  # fmt: skip
    if "noisy" in parts:
        t0, c0 = time.perf_counter(), time.process_time()
        noisy = _case(a, b, car_a, car_b, noisy_rest, sigma)
        if old is not None:
            before = old["noisy"]
            best = refine(noisy, _old_fit(noisy, before, before["fit_runs"]))
            if list(best.x) == list(before["x"]) and before["ess"] >= min_ess(noisy.confidence):
                # the fit did not move and the region had enough effective draws, so today's
                # sampler (which only adds draws below min_ess) gives the same region
                out["noisy"] = before | {"refined_from": before["x"]}
                return out
        elif known is None:
            best = fit(noisy)
        else:
            x = known["x"]
            best = Fit(tuple(x), known["cost"], tuple(residuals(noisy, x)), known["fit_runs"])
        region = monte_carlo(noisy, best, samples=samples)
        assert region is not None
        out["noisy"] = {
            "sigma": sigma,
            "x": list(best.x),
            "cost": best.cost,
            "low": list(region.low),
            "high": list(region.high),
            "joint": region.joint_contains([0, 2], [truth[0], truth[2]]),
            "ess": region.ess,
            "runs": best.evaluations + region.evaluations,
            "fit_runs": best.evaluations,
            "fit_reused": known is not None,
            "seconds": time.perf_counter() - t0,
            "cpu": time.process_time() - c0,
            "truth_cost": 0.5 * float(np.sum(residuals(noisy, truth) ** 2)),
            "temperature": region.temperature,
            "proposals": [list(p) for p in region.proposals],
            "proposal_costs": list(region.proposal_costs),
            "proposal_logq": list(region.proposal_logq),
        }
        if old is not None:
            out["noisy"] |= {"refined_from": old["noisy"]["x"], "fit_reused": True}
    return out


def roundtrip(
    cases: int,
    samples: int,
    workers: int,
    out: Path,
    seed: int,
    parts: tuple[str, ...],
    fits: Path | None = None,
    refined: Path | None = None,
    only: list[int] | None = None,
) -> None:
    """Run (or resume) the round trip's ``parts`` and print its tables.

    A case's parts are merged over the lines of ``out`` (a later run can add the noise-free
    fit to cases that ran only the noisy one). ``fits``: an earlier run's file whose noisy
    fits are reused (same seed), so that only their regions are drawn again. ``refined``: an
    earlier run's file (same seed, both parts) whose fits are refined (``refine``).
    ``only``: run just these cases, in this order (``None``: all ``cases``).
    """
    known: dict[int, dict[str, Any]] = {}
    if refined is not None:
        earlier: dict[int, dict[str, Any]] = {}
        for line in refined.read_text().splitlines():
            row = json.loads(line)
            earlier[row["k"]] = earlier.get(row["k"], {}) | row
        known = {
            k: {"refine": row} for k, row in earlier.items() if "exact" in row and "noisy" in row
        }
    if fits is not None:
        for line in fits.read_text().splitlines():
            row = json.loads(line)
            if "noisy" in row:
                n = row["noisy"]
                inside = sum(math.isfinite(c) for c in n["proposal_costs"])
                runs = n.get("fit_runs", n["runs"] - inside - 2 * len(n["x"]))
                known[row["k"]] = {"x": n["x"], "cost": n["cost"], "fit_runs": runs}
    done: dict[int, dict[str, Any]] = {}
    if out.exists():
        for line in out.read_text().splitlines():
            row = json.loads(line)
            done[row["k"]] = done.get(row["k"], {}) | row
    todo = []
    for k in range(cases) if only is None else only:
        missing = tuple(p for p in parts if p not in done.get(k, {}))
        if missing:
            todo.append((k, seed, samples, missing, known.get(k)))
    ex = make_executor("local", workers)
    t0 = time.perf_counter()
    with out.open("a") as f:
        for row in ex.map_unordered(_one_case, todo):
            if row is not None:
                f.write(json.dumps(row, sort_keys=True) + "\n")
                f.flush()
                done[row["k"]] = done.get(row["k"], {}) | row
    rows = [r for r in done.values() if "noisy" in r]
    print(f"{len(todo)} cases run in {time.perf_counter() - t0:.0f} s")
    print(table(sorted(rows, key=lambda r: r["k"])))


def _cpu() -> float:
    """User + system CPU seconds of this process and its finished children."""
    me = resource.getrusage(resource.RUSAGE_SELF)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    return me.ru_utime + me.ru_stime + kids.ru_utime + kids.ru_stime


def speed(samples: int, workers: int) -> None:
    """Time the 4-unknown reconstruction of the paper demo's case with its region.

    Twice in the same run, on the same pool: without the local search (the fit as it was
    before ``reconstruction.refine``) and with it (today's default).
    """
    import tomllib

    data = tomllib.loads(DEMO_CASE.read_text())
    data["unknowns"].setdefault("impact", {})["restitution"] = [0.0, 0.4]
    case = case_from_dict(data, str(DEMO_CASE))
    ex = make_executor("local", workers)
    for local in (False, True):
        marks: dict[str, float] = {}
        t0 = time.perf_counter()

        def told(
            stage: str, done: int, total: int, marks: dict[str, float] = marks, t0: float = t0
        ) -> None:
            marks[stage] = time.perf_counter() - t0

        cpu0 = _cpu()
        result = reconstruct(case, ex, workers, told, samples=samples, local=local)
        seconds = time.perf_counter() - t0
        cpu = _cpu() - cpu0
        fitted = marks.get("region", seconds) if result.region is None else marks["polish"]
        print(
            f"{'with' if local else 'without'} the local search: {len(case.unknowns)} unknowns, "
            f"{samples} draws, {workers} workers: {seconds:.1f} s (search and polish "
            f"{fitted:.1f} s, region {marks.get('region', fitted) - fitted:.1f} s, best fit "
            f"re-run with frames and safety {seconds - marks.get('region', fitted):.1f} s)"
        )
        for u in result.report["unknowns"]:
            r = u.get("region", {})
            print(
                f"  {u['name']:28} {u['estimate']:8.3f}  "
                f"[{r.get('low', math.nan):.3f}, {r.get('high', math.nan):.3f}]"
            )
        print(
            f"  fit: {result.best.evaluations} runs, cost {result.best.cost:.4f}; "
            f"verdict: {result.report['fit']['verdict']}"
        )
        if result.region is not None:
            print(
                f"  region: {result.region.evaluations} runs, effective sample size "
                f"{result.region.ess:.0f} of {samples}"
            )
        print(
            f"  CPU time (this process and its workers): {cpu:.1f} s, i.e. {cpu / workers:.1f} s "
            f"on {workers} otherwise idle cores; load average now {os.getloadavg()[0]:.1f}"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("what", choices=("speed", "roundtrip", "table"))
    parser.add_argument("--cases", type=int, default=200)
    parser.add_argument("--samples", type=int, default=None)
    parser.add_argument("--workers", type=int, default=min(2, os.cpu_count() or 1))
    parser.add_argument("--out", type=Path, default=Path("roundtrip.jsonl"))
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--fits", type=Path, default=None, help="reuse this run's noisy fits")
    parser.add_argument(
        "--refine", type=Path, default=None, help="refine this (older) run's fits (see above)"
    )
    parser.add_argument("--only", default=None, help="run just these cases: k1,k2,...")
    parser.add_argument(
        "--parts",
        default="exact,noisy",
        help="reconstructions of each case: exact (noise-free), noisy (with the region)",
    )
    args = parser.parse_args()
    if args.what == "speed":
        speed(200 if args.samples is None else args.samples, args.workers)
    elif args.what == "table":
        merged: dict[int, dict[str, Any]] = {}
        for line in args.out.read_text().splitlines():
            row = json.loads(line)
            merged[row["k"]] = merged.get(row["k"], {}) | row
        print(table(sorted(merged.values(), key=lambda r: r["k"])))
    else:
        roundtrip(
            args.cases,
            100 if args.samples is None else args.samples,
            args.workers,
            args.out,
            args.seed,
            tuple(p for p in ("exact", "noisy") if p in args.parts.split(",")),
            args.fits,
            args.refine,
            None if args.only is None else [int(k) for k in args.only.split(",")],
        )


if __name__ == "__main__":
    main()
