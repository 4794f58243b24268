"""The mutation targets (modules, covering tests, score to reach) and their scratch copies."""

from __future__ import annotations

import functools
import json
import subprocess
import tomllib
from pathlib import Path

import attrs

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = (
    *("devs_crash", "atomic_models", "coupled_models", "maps", "sweeps"),
    *("animation", "devs_crash_cli", "interop", "reconstruction"),
)
EQUIVALENT = ROOT / "benchmarks" / "mutation_equivalent.toml"


class MutationRunError(RuntimeError):
    """A mutation tool did not run to the end."""


@attrs.frozen
class Target:
    """One mutation target: modules (globs) to mutate, the tests that may cover them, the goal."""

    name: str
    modules: tuple[str, ...]
    tests: tuple[str, ...]
    threshold: float
    kind: str = "python"  # "python" (mutmut) or "js" (Stryker)
    command: str = ""  # js: the test command Stryker runs per mutant
    exclude: tuple[str, ...] = ()  # modules the globs name that are not mutated (and why, below)


TARGETS = {
    t.name: t
    for t in (
        # devs_crash/testing.py is the property tests' generator of random models: mutating
        # it tests the tests' inputs (and makes hypothesis search for minutes), not the kernel.
        Target(
            "kernel",
            ("devs_crash/*.py",),
            ("tests/kernel",),
            0.9,
            exclude=("devs_crash/testing.py",),
        ),
        # The physics' callers' tests too: tests/models (the detector, vehicles, run-out,
        # pedestrians meeting cars (vru_impact), yielding (motion), the catalog and IDM
        # (validators)), tests/safety (LegTrack of tracks.py), the VRU scenarios and the
        # registry (vru_impact, validators), the run file's VRU frames (about 75 s in all on
        # an idle core). Left out, slow for what they add per mutant: the browser tests
        # (tests/replay/test_replay_invariant.py, test_replay_vru.py: a Chromium per test),
        # tests/replay/test_export.py (GIF encoding in a subprocess), the CLI tests (a
        # subprocess each), and tests/scenario/test_ncap_sampled.py, tests/fuzz/test_fuzz.py
        # and test_api.py (17 s together, reaching the physics only through the detector
        # and vehicles that tests/models already runs).
        Target(
            "physics",
            ("atomic_models/physics/*.py",),
            (
                "tests/physics",
                "tests/models",
                "tests/safety",
                "tests/scenario/test_vru.py",
                "tests/scenario/test_ncap_vru.py",
                "tests/scenario/test_vru_start_time.py",
                "tests/scenario/test_registry.py",
                "tests/runfile/test_mut_runfile_frames.py",
                "tests/fuzz/test_fuzz_vru.py",
            ),
            0.9,
        ),
        Target("safety", ("atomic_models/safety/*.py",), ("tests/safety",), 0.9),
        Target(
            "runfile",
            ("coupled_models/runfile/*.py",),
            (
                "tests/scenario/test_scenario.py",
                "tests/scenario/test_runfile_collisions.py",
                "tests/replay/test_replay.py",
                "tests/scenario/test_mut_runfile.py",
                "tests/scenario/test_mut_runfile_schedule.py",
                "tests/runfile",  # the writer's own tests (build.py)
            ),
            0.9,
        ),
        # test_dask.py starts a real Dask scheduler and worker for each mutant (7 of the 12 s
        # the sweep tests take); it alone reaches DaskExecutor.map_unordered, whose mutants are
        # then "no tests" (triaged in docs/quality.md). Options ("--ignore=…") go to pytest as is.
        Target(
            "sweeps",
            ("sweeps/*.py",),
            (
                "tests/sweeps",
                "--ignore=tests/sweeps/test_dask.py",
                "tests/cli/test_cli_sweep_progress.py",
            ),
            0.8,
        ),
        # The command bodies (round 4: registered by a call, so mutmut mutates them) are also
        # reached in-process by their own areas' tests: plot / export (tests/replay/test_plots.py,
        # test_export.py), replay (test_replay.py), export-xosc / import-xosc / check-xosc
        # (tests/interop), trace and teach (tests/kernel), paper and ncap (tests/scenario);
        # 42 s together on an idle core. Left out: the browser tests, and
        # tests/reconstruction/test_cli_reconstruct.py (its fits take minutes per test).
        Target(
            "cli",
            ("devs_crash_cli/*.py",),
            (
                "tests/cli",
                "tests/replay/test_plots.py",
                "tests/replay/test_export.py",
                "tests/replay/test_replay.py",
                "tests/interop/test_interop_import.py",
                "tests/interop/test_interop_export.py",
                "tests/kernel/test_kernel_trace.py",
                "tests/kernel/test_teach_page.py",
                "tests/scenario/test_paper.py",
                "tests/scenario/test_ncap.py",
            ),
            0.8,
        ),
        Target(
            "replay_js",
            ("animation/static/timeline.js", "animation/static/collision.js:1-77"),
            ("tests/replay/js",),
            0.8,
            kind="js",
            command="node --test tests/replay/js/",
        ),
        Target(
            "replay_js_browser",
            ("animation/static/timeline.js:13-81",),
            ("tests/replay/test_replay_crash_frame.py",),
            0.8,
            kind="js",
            command="{python} -m pytest -x -q -p no:cacheprovider tests/replay/test_replay_crash_frame.py",
        ),
    )
}


def modules_of(target: Target) -> tuple[str, ...]:
    """The files a target's globs name (``__init__.py`` and ``exclude`` left out), sorted."""
    found: set[str] = set()
    for pattern in target.modules:
        path, _, lines = pattern.partition(":")
        hits = sorted(str(p.relative_to(ROOT)) for p in ROOT.glob(path))
        hits = [h for h in hits if not h.endswith("__init__.py") and h not in target.exclude]
        found.update(h + (f":{lines}" if lines else "") for h in hits)
    return tuple(sorted(found))


def module_of(mutant: str) -> str:
    """The file of a mutmut mutant: ``devs_crash.bags.xǁBagsǁtake__mutmut_3`` → ``devs_crash/bags.py``."""
    dotted = mutant.rpartition(".")[0]
    return dotted.replace(".", "/") + ".py"


@functools.cache
def equivalents() -> dict[str, str]:
    """Mutant name → why it is equivalent, from ``benchmarks/mutation_equivalent.toml``."""
    if not EQUIVALENT.is_file():
        return {}
    data = tomllib.loads(EQUIVALENT.read_text(encoding="utf-8"))
    out: dict[str, str] = {}
    for i, row in enumerate(data.get("mutant", [])):
        name, why = row.get("name"), row.get("why")
        if not isinstance(name, str) or not isinstance(why, str) or not why.strip():
            raise MutationRunError(
                f"{EQUIVALENT}: mutant #{i + 1} needs a 'name' and a non-empty 'why' (got {row!r})"
            )
        out[name] = why
    return out


def _copy_tracked(dest: Path) -> None:
    """Copy the git-tracked files of the work tree into ``dest`` (unchanged files kept as they are)."""
    listed = subprocess.run(
        ["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
        cwd=ROOT,
        check=True,
        capture_output=True,
    ).stdout.split(b"\0")
    for raw in listed:
        if not raw:
            continue
        rel = Path(raw.decode())
        src = ROOT / rel
        out = dest / rel
        if not src.is_file() or src.is_symlink():
            continue
        if rel.name == "pyproject.toml" and len(rel.parts) == 1:
            continue  # written by scratch() with the mutmut table
        data = src.read_bytes()
        if out.is_file() and out.read_bytes() == data:
            continue
        # A changed file gets a fresh mtime (mutmut regenerates a module's mutants only when
        # its source is newer than them; copy2's old mtime hid changes), and mutmut's own
        # copy goes, so that it copies the new one (it copies a file only when absent).
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_bytes(data)
        (dest / "mutants" / rel).unlink(missing_ok=True)
    if (ROOT / "node_modules").is_dir():
        # mutmut runs the tests in mutants/, where replay --3d looks for three.js too
        for link in (dest / "node_modules", dest / "mutants" / "node_modules"):
            if not link.exists():
                link.parent.mkdir(parents=True, exist_ok=True)
                link.symlink_to((ROOT / "node_modules").resolve())


def mutmut_table(target: Target, modules: tuple[str, ...]) -> str:
    """The ``[tool.mutmut]`` table for some modules of a target (TOML text)."""
    tests = ", ".join(
        json.dumps(t) for t in target.tests if t.startswith("-") or (ROOT / t).exists()
    )
    only = ", ".join(json.dumps(m) for m in modules)
    sources = sorted({m.split("/")[0] for m in modules})
    also = [p + "/" for p in PACKAGES if p not in sources] + ["benchmarks/", "examples/", "docs/"]
    also += ["mkdocs.yml", "README.md", "package.json"]
    return (
        "\n[tool.mutmut]\n"
        f"source_paths = {json.dumps(sources)}\n"
        f"only_mutate = [{only}]\n"
        f"also_copy = {json.dumps(also)}\n"
        f"pytest_add_cli_args_test_selection = [{tests}]\n"
        'pytest_add_cli_args = ["-p", "no:cacheprovider", "-q", "-p", "no:randomly"]\n'
    )


def scratch(target: Target, modules: tuple[str, ...], work: Path) -> Path:
    """The target's scratch copy at ``work``, refreshed from the work tree, mutmut's state kept.

    When the modules to mutate change, mutmut 3.10 would keep stale state: a module it only
    copied on an earlier run (not mutated then) has a copy newer than its source, which it
    takes for "already mutated", and its test map covers only the functions mutated then
    ("no test case for any mutant"). So on such a change the copies of the modules now
    mutated are removed (regenerated; their outcomes in ``.meta`` stay) and so is the test
    map (recollected: one pass of the target's tests).
    """
    work.mkdir(parents=True, exist_ok=True)
    _copy_tracked(work)
    base = (ROOT / "pyproject.toml").read_text(encoding="utf-8")
    text = base + mutmut_table(target, modules)
    conf = work / "pyproject.toml"
    if not conf.is_file() or conf.read_text(encoding="utf-8") != text:
        if conf.is_file():
            for module in modules:
                (work / "mutants" / module.partition(":")[0]).unlink(missing_ok=True)
            (work / "mutants" / "mutmut-stats.json").unlink(missing_ok=True)
        conf.write_text(text, encoding="utf-8")
    for module in modules:
        # A module left out of an earlier run's only_mutate was copied unmutated, after its
        # source's mtime, so mutmut would keep it so: drop that copy (results are kept by
        # function hash in its .meta file).
        copy = work / "mutants" / module.partition(":")[0]
        if copy.is_file() and "__mutmut_orig" not in copy.read_text(encoding="utf-8"):
            copy.unlink()
    return work
