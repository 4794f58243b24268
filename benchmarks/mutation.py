"""Mutation testing (issue 18): mutmut over the Python packages, Stryker over the replay's JS.

Each target names the modules to mutate, the test files that may cover them and the score it
must reach. The Python side keeps one scratch copy of the git-tracked tree per target (under
``--work``), writes a ``[tool.mutmut]`` table there and runs ``mutmut run``: mutmut 3 first
records which tests reach each function, then runs only those for each mutant, and keeps every
outcome in the scratch copy, so a stopped run resumes where it stopped. The outcomes are
written as one JSON file per module (``--results``). The JS side runs Stryker's command runner
with the replay's fast Node tests (or, for ``replay_js_browser``, its browser tests).

    nice -n 19 python -m benchmarks.mutation run --targets kernel,physics,safety,runfile
    nice -n 19 python -m benchmarks.mutation run --targets kernel --modules devs_crash/bags.py
    python -m benchmarks.mutation run --targets kernel --rerun-survivors   # after new tests
    nice -n 19 python -m benchmarks.mutation run --targets physics --sample 200 --seed 0
    nice -n 19 python -m benchmarks.mutation run --targets physics --sample 200 --seed 18 --batch 50
    python -m benchmarks.mutation ci --seed 0 --max 40                      # the CI subset

Scores are ``killed / (killed + survived)``; timeouts count as killed (as mutmut and Stryker do),
mutants no test reaches count as survived. Mutants listed in ``benchmarks/mutation_equivalent.toml``
(each with the reason it changes no behaviour) are reported apart and left out of the score.
docs/quality.md records the runs and triages every survivor.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from benchmarks.mutation_ci import add_ci_parser
from benchmarks.mutation_js import run_stryker
from benchmarks.mutation_targets import (
    ROOT,
    TARGETS,
    MutationRunError,
    Target,
    equivalents,
    module_of,
    modules_of,
    scratch,
)
from benchmarks.mutmut_runner import (
    KILLED,
    SURVIVED,
    WORK,
    diffs,
    draw,
    mutant_names,
    outcomes,
    run_names,
    sample,
)

RESULTS = ROOT / "benchmarks" / "results" / "mutation"


def run_mutmut(
    target: Target, modules: tuple[str, ...], max_children: int, names: tuple[str, ...] = ()
) -> dict[str, str]:
    """Run mutmut over ``modules`` (all, or only the mutants ``names``); their outcomes."""
    work = scratch(target, modules, WORK / target.name)
    run_names(work, target.name, max_children, names)
    wanted = set(modules)
    return {k: v for k, v in outcomes(work).items() if module_of(k) in wanted}


def run_batches(
    target: Target, modules: tuple[str, ...], args: argparse.Namespace, names: tuple[str, ...]
) -> dict[str, str]:
    """Run a sample ``--batch`` mutants at a time in the order drawn, results after each batch.

    mutmut runs the mutants it is given fast ones first, so a run stopped part-way would
    leave a sample biased towards cheap mutants; batches in draw order leave a uniform one
    (each batch's results are written before the next starts). The scratch copy is refreshed
    once, before the first batch: tests written meanwhile wait for ``--rerun-survivors``.
    ``names`` (survivors to re-run, ``--mutants``) go after the sample.
    """
    work = scratch(target, modules, WORK / target.name)
    pool = mutant_names(work, modules)
    drawn = draw(pool, args.seed, args.sample)[args.skip :]
    order = [*drawn, *sorted(set(names) - set(drawn))]
    print(f"{target.name}: {len(drawn)} mutants drawn with seed {args.seed}", flush=True)
    wanted = set(modules)
    found: dict[str, str] = {}
    for start in range(0, len(order), args.batch):
        run_names(work, target.name, args.max_children, tuple(order[start : start + args.batch]))
        ran = set(order[: start + args.batch])  # older verdicts (other tests) count as not run
        found = {
            k: (v if k in ran else "not checked")
            for k, v in outcomes(work).items()
            if module_of(k) in wanted
        }
        for module in modules:
            write_results(module_summary(target, module, found, {}), args.results)
        done = min(start + args.batch, len(order))
        print(f"{target.name}: {done} of {len(order)} run", flush=True)
    return found


def module_summary(
    target: Target, module: str, found: dict[str, str], diffs: dict[str, str]
) -> dict[str, object]:
    """Counts, score and survivors of one module."""
    skip = equivalents()
    file = module.partition(":")[0]
    owner = (lambda k: k.partition(":")[0]) if target.kind == "js" else module_of
    mine = {k: v for k, v in found.items() if owner(k) == file}
    killed = sorted(k for k, v in mine.items() if v in KILLED)
    survived = sorted(k for k, v in mine.items() if v in SURVIVED and k not in skip)
    equivalent = sorted(k for k, v in mine.items() if v in SURVIVED and k in skip)
    total = len(killed) + len(survived)
    return {
        "module": module,
        "target": target.name,
        "tool": "mutmut" if target.kind == "python" else "stryker",
        "tests": list(target.tests),
        "mutants": len(mine),
        "killed": len(killed),
        "survived": len(survived),
        "equivalent": {k: skip[k] for k in equivalent},
        "not_run": sorted(k for k, v in mine.items() if v not in KILLED + SURVIVED),
        "score": round(len(killed) / total, 4) if total else None,
        "threshold": target.threshold,
        "survivors": {k: diffs.get(k, "") for k in survived},
    }


def _diffs(target: Target, found: dict[str, str]) -> dict[str, str]:
    """``mutmut show`` of every survivor (one process for them all)."""
    return diffs(WORK / target.name, sorted(k for k, v in found.items() if v in SURVIVED))


def write_results(summary: dict[str, object], results: Path) -> Path:
    """One module's summary as ``results/<dotted module>.json`` (sorted keys, whole or nothing)."""
    results.mkdir(parents=True, exist_ok=True)
    name = str(summary["module"]).removesuffix(".py").replace("/", ".").replace(":", "_")
    path = results / f"{name}.json"
    part = path.with_suffix(".json.part")
    part.write_text(json.dumps(summary, sort_keys=True, indent=2, ensure_ascii=False) + "\n")
    part.replace(path)
    return path


def _report(summary: dict[str, object]) -> str:
    """One line per module: counts and score against the threshold."""
    score = summary["score"]
    shown = "n/a" if score is None else f"{100 * float(str(score)):.1f} %"
    eq, not_run = summary["equivalent"], summary["not_run"]
    assert isinstance(eq, dict) and isinstance(not_run, list)
    return (
        f"{summary['module']}: {summary['mutants']} mutants, {summary['killed']} killed, "
        f"{summary['survived']} survived, {len(eq)} equivalent, "
        f"{len(not_run)} not run yet, score {shown} "
        f"(target {100 * float(str(summary['threshold'])):.0f} %)"
    )


def cmd_run(args: argparse.Namespace) -> int:
    """Run whole targets (or some of their modules) and write a results file per module."""
    for name in args.targets.split(","):
        if name not in TARGETS:
            raise SystemExit(f"--targets: unknown target {name!r} (known: {', '.join(TARGETS)})")
        target = TARGETS[name]
        modules = modules_of(target)
        if args.modules:
            modules = tuple(m for m in modules if m in args.modules.split(","))
        if target.kind == "js":
            found, diffs = run_stryker(target, modules, WORK / target.name)
        else:
            names: tuple[str, ...] = ()
            if args.rerun_survivors:
                before = {
                    k: v for k, v in outcomes(WORK / target.name).items() if module_of(k) in modules
                }
                names = tuple(sorted(k for k, v in before.items() if v in SURVIVED))
                if not names:
                    print(f"{name}: no survivors to re-run")
            names = tuple(sorted({*names, *(n for n in args.mutants.split(",") if n)}))
            if args.sample and args.batch:
                found = run_batches(target, modules, args, names)
            else:
                if args.sample:  # with --rerun-survivors: the sample and the survivors
                    work = scratch(target, modules, WORK / target.name)
                    pool = mutant_names(work, modules)
                    drawn = sample(pool, args.seed, args.sample)
                    names = tuple(sorted({*set(names) & set(pool), *drawn}))
                    print(f"{name}: {len(drawn)} mutants drawn with seed {args.seed}", flush=True)
                found = run_mutmut(target, modules, args.max_children, names)
            diffs = _diffs(target, found)
        for module in modules:
            summary = module_summary(target, module, found, diffs)
            write_results(summary, args.results)
            print(_report(summary), flush=True)
    return 0


def cmd_report(args: argparse.Namespace) -> int:
    """Write the results files from the outcomes stored so far (a run stopped or still going)."""
    for name in args.targets.split(","):
        target = TARGETS[name]
        modules = modules_of(target)
        if target.kind == "js":
            raise SystemExit(f"--targets: {name} is a Stryker target; its results come from run")
        if args.modules:
            modules = tuple(m for m in modules if m in args.modules.split(","))
        found = {k: v for k, v in outcomes(WORK / target.name).items() if module_of(k) in modules}
        if args.sample:  # only the draw's verdicts (and --mutants'): older ones count as not run
            work = scratch(target, modules, WORK / target.name)
            keep = {*draw(mutant_names(work, modules), args.seed, args.sample)}
            keep |= {n for n in args.mutants.split(",") if n}
            found = {k: (v if k in keep else "not checked") for k, v in found.items()}
        diffs = _diffs(target, found) if args.diffs else {}
        for module in modules:
            summary = module_summary(target, module, found, diffs)
            write_results(summary, args.results)
            print(_report(summary), flush=True)
    return 0


def cmd_table(args: argparse.Namespace) -> int:
    """Print the results files as the Markdown table of docs/quality.md."""
    print("| module | tool | mutants | killed | survived | equivalent | not run | score | target |")
    print("| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
    for path in sorted(args.results.glob("*.json")):
        r = json.loads(path.read_text(encoding="utf-8"))
        if not r["mutants"]:
            continue
        score = "n/a" if r["score"] is None else f"{100 * r['score']:.1f} %"
        print(
            f"| `{r['module']}` | {r['tool']} | {r['mutants']} | {r['killed']} | {r['survived']} "
            f"| {len(r['equivalent'])} | {len(r['not_run'])} | {score} | {100 * r['threshold']:.0f} % |"
        )
    return 0


def main(argv: list[str] | None = None) -> int:
    """``run`` whole targets or ``ci`` a seeded sample; print the scores."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="mutate whole targets (resumable), a results file per module")
    run.add_argument("--targets", default="kernel", help=f"comma list of {', '.join(TARGETS)}")
    run.add_argument("--modules", default="", help="comma list: only these modules of the targets")
    run.add_argument("--max-children", type=int, default=2, help="mutmut workers")
    run.add_argument("--results", type=Path, default=RESULTS, help="folder of per-module JSON")
    run.add_argument(
        "--rerun-survivors", action="store_true", help="run again only the mutants that survived"
    )
    run.add_argument(
        "--sample", type=int, default=0, help="run only N mutants of the modules, drawn by --seed"
    )
    run.add_argument("--seed", type=int, default=0, help="seed of --sample (random.Random)")
    run.add_argument(
        "--batch", type=int, default=0, help="run --sample N at a time in draw order (stoppable)"
    )
    run.add_argument("--mutants", default="", help="comma list: run these mutants (by name) too")
    run.add_argument(
        "--skip", type=int, default=0, help="with --batch: skip the first K drawn (run before)"
    )
    run.set_defaults(func=cmd_run)
    rep = sub.add_parser("report", help="results files from the outcomes stored so far")
    rep.add_argument("--targets", default="kernel", help="comma list of targets")
    rep.add_argument("--results", type=Path, default=RESULTS, help="folder of per-module JSON")
    rep.add_argument("--diffs", action="store_true", help="add each survivor's diff (slow)")
    rep.add_argument("--modules", default="", help="comma list: only these modules of the targets")
    rep.add_argument(
        "--sample", type=int, default=0, help="count only the verdicts of this seeded draw"
    )
    rep.add_argument("--seed", type=int, default=0, help="seed of --sample (random.Random)")
    rep.add_argument("--mutants", default="", help="comma list: count these mutants' verdicts too")
    rep.set_defaults(func=cmd_report)
    tab = sub.add_parser("table", help="the results files as a Markdown table")
    tab.add_argument("--results", type=Path, default=RESULTS, help="folder of per-module JSON")
    tab.set_defaults(func=cmd_table)
    add_ci_parser(sub)
    args = parser.parse_args(argv)
    try:
        return int(args.func(args))
    except MutationRunError as err:
        print(f"mutation: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
