"""Running mutmut in a scratch copy: its environment, its verdicts, and seeded samples of mutants.

The shared bottom of ``benchmarks.mutation`` (whole targets) and ``benchmarks.mutation_ci``
(the CI subset), so neither imports the other inside a function.
"""

from __future__ import annotations

import json
import os
import random
import subprocess
import sys
from pathlib import Path

from benchmarks.mutation_targets import MutationRunError, equivalents

__all__ = [
    "KILLED",
    "SURVIVED",
    "WORK",
    "diffs",
    "draw",
    "env",
    "mutant_names",
    "mutmut",
    "outcomes",
    "refused",
    "run_names",
    "sample",
]

WORK = Path(os.environ.get("DEVS_CRASH_MUTATION_WORK", "/tmp/devs-crash-mutation"))
KILLED = ("killed", "timeout", "segfault")
SURVIVED = ("survived", "no tests")


def env(work: Path | None = None) -> dict[str, str]:
    """The tools' environment: the scratch copy's own code, fixed hash and hypothesis seeds.

    ``PYTHONPATH`` is the scratch copy's ``mutants/`` folder, so that a test's subprocess
    (an example run with ``sys.executable``) imports the mutated code too, not whatever
    ``devs_crash`` is installed (the mutant under test is chosen by the environment, which
    the subprocess inherits).
    """
    out = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    if work is not None:
        out["PYTHONPATH"] = str(work / "mutants")
    out["PYTHONHASHSEED"] = "0"
    out["HYPOTHESIS_PROFILE"] = "repeatable"  # tests/conftest.py: the same examples every run
    out["MPLBACKEND"] = "Agg"
    return out


def mutmut(work: Path, *args: str) -> subprocess.CompletedProcess[str]:
    """``python -m mutmut ARGS`` in the scratch copy."""
    # PYTHONPATH names mutants/: it must exist when Python starts, or the import system
    # caches it as missing and never looks there (a fresh copy's first run).
    (work / "mutants").mkdir(parents=True, exist_ok=True)
    return subprocess.run(
        [sys.executable, "-m", "mutmut", *args],
        cwd=work,
        env=env(work),
        capture_output=True,
        text=True,
    )


def outcomes(work: Path) -> dict[str, str]:
    """Every mutant's outcome so far in a scratch copy (``mutmut results --all true``)."""
    listed = mutmut(work, "results", "--all", "true")
    out: dict[str, str] = {}
    for line in listed.stdout.splitlines():
        name, sep, status = line.strip().rpartition(": ")
        if sep and "__mutmut_" in name:
            out[name] = status.strip()
    return out


def refused(stdout: str) -> bool:
    """Whether mutmut stopped before running mutants (its clean or stats run failed).

    mutmut 3.10 then prints the reason and exits 0 or 1, like a finished run.
    """
    return "Failed to run clean test" in stdout or "failed to collect stats" in stdout


def run_names(work: Path, label: str, max_children: int, names: tuple[str, ...] = ()) -> None:
    """``mutmut run`` in ``work`` (all mutants, or only ``names``); raise if it did not run.

    Raises:
        MutationRunError: an exit status other than 0 or 1, or a refused clean/stats run.
    """
    run = mutmut(work, "run", "--max-children", str(max_children), *names)
    if run.returncode not in (0, 1) or refused(run.stdout):
        raise MutationRunError(
            f"mutmut {label}: exit {run.returncode}\n{run.stdout[-2000:]}\n{run.stderr[-3000:]}"
        )


_LIST = """
import json, sys
from pathlib import Path
from mutmut.mutation.file_mutation import mutate_file_contents
from mutmut.utils.format_utils import get_mutant_name
out = []
for module in sys.argv[1:]:
    made = mutate_file_contents(module, Path(module).read_text(encoding="utf-8"))
    out += [get_mutant_name(Path(module), n) for n in made.mutant_names]
print(json.dumps(sorted(out)))
"""


def mutant_names(work: Path, modules: tuple[str, ...]) -> list[str]:
    """Every mutant mutmut makes of ``modules`` (its own generator, in the scratch copy ``work``)."""
    made = subprocess.run(
        [sys.executable, "-c", _LIST, *modules],
        cwd=work,
        env=env(work),
        capture_output=True,
        text=True,
    )
    if made.returncode != 0:
        raise MutationRunError(
            f"listing the mutants of {', '.join(modules)}: {made.stderr[-2000:]}"
        )
    names: list[str] = json.loads(made.stdout)
    return names


_SHOW = """
import json, sys
from mutmut.mutation.data import SourceFileMutationData
from mutmut.mutation.diff_apply import get_diff_for_mutant
from mutmut.stats import status_by_exit_code
from mutmut.utils.file_utils import walk_mutatable_files
wanted = set(json.load(sys.stdin))
out = {}
for path in walk_mutatable_files():
    data = SourceFileMutationData(path=path)
    data.load()
    for name in sorted(wanted & set(data.exit_code_by_key)):
        status = status_by_exit_code[data.exit_code_by_key[name]]
        out[name] = f"# {name}: {status}\\n" + get_diff_for_mutant(name, path=path) + "\\n"
print(json.dumps(out))
"""


def diffs(work: Path, names: list[str]) -> dict[str, str]:
    """``mutmut show NAME`` of every mutant ``names`` in one process (the same text).

    ``mutmut show`` reads every mutated file's index to find one mutant, so a process per
    survivor took about 30 s each under load; this reads them once.
    """
    shown = subprocess.run(
        [sys.executable, "-c", _SHOW],
        cwd=work,
        env=env(work),
        input=json.dumps(names),
        capture_output=True,
        text=True,
    )
    if shown.returncode != 0:
        raise MutationRunError(f"showing {len(names)} mutants: {shown.stderr[-2000:]}")
    found: dict[str, str] = json.loads(shown.stdout)
    return found


def draw(pool: list[str], seed: int, most: int) -> list[str]:
    """``most`` mutants drawn with ``random.Random(seed)`` from the sorted pool, in draw order.

    Every prefix of the draw is itself a uniform sample, so a run stopped part-way through it
    still measures an unbiased one (mutmut runs fast mutants first). Equivalents stay in the
    pool (the results report them apart): listing one later must not change the draw.
    """
    pool = sorted(pool)
    if len(pool) <= most:
        return random.Random(seed).sample(pool, len(pool))
    return random.Random(seed).sample(pool, most)


def sample(pool: list[str], seed: int, most: int) -> list[str]:
    """``most`` mutants drawn with ``random.Random(seed)`` from the sorted pool (equivalents out)."""
    pool = sorted(n for n in pool if n not in equivalents())
    if len(pool) <= most:
        return pool
    return sorted(random.Random(seed).sample(pool, most))
