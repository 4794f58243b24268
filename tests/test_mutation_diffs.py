"""benchmarks.mutmut_runner.diffs: every mutant's ``mutmut show`` text, read in one process."""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest

from benchmarks.mutmut_runner import SURVIVED, diffs, mutmut, outcomes

pytest.importorskip("mutmut")

CALC = """
def clamp(x, lo, hi):
    if x < lo:
        return lo
    if x > hi:
        return hi
    return x
"""

TESTS = """
from pkg.calc import clamp


def test_inside():
    assert clamp(5, 0, 10) == 5


def test_below():
    assert clamp(-1, 0, 10) == 0
"""


@pytest.fixture(scope="module")
def project(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A one-function project that mutmut 3 has run whole (some mutants survive: no test above ``hi``)."""
    work = tmp_path_factory.mktemp("mutmut-project")
    (work / "pkg").mkdir()
    (work / "pkg" / "__init__.py").write_text("", encoding="utf-8")
    (work / "pkg" / "calc.py").write_text(CALC, encoding="utf-8")
    (work / "tests").mkdir()
    (work / "tests" / "test_calc.py").write_text(TESTS, encoding="utf-8")
    (work / "pyproject.toml").write_text(
        textwrap.dedent(
            """
            [tool.mutmut]
            source_paths = ["pkg"]
            pytest_add_cli_args = ["-p", "no:cacheprovider", "-q", "-p", "no:randomly"]
            """
        ),
        encoding="utf-8",
    )
    ran = mutmut(work, "run", "--max-children", "1")
    assert ran.returncode in (0, 1), ran.stdout[-2000:] + ran.stderr[-2000:]
    return work


def test_diffs_equal_mutmut_show_for_every_mutant(project: Path) -> None:
    """Law: ``diffs(work, names)[n]`` is exactly ``mutmut show n``'s output, for every mutant.

    The oracle is the tool itself, one process per mutant (what ``_diffs`` ran before).
    The project is small but real: mutmut made and ran its mutants, and some survive.
    """
    found = outcomes(project)
    names = sorted(found)
    assert any(v in SURVIVED for v in found.values())  # the fixture did make survivors
    shown = diffs(project, names)
    assert sorted(shown) == names
    for n in names:
        assert shown[n] == mutmut(project, "show", n).stdout
        assert shown[n].startswith(f"# {n}: {found[n]}\n")
        assert "\n-" in shown[n] and "\n+" in shown[n]


def test_unknown_names_are_left_out(project: Path) -> None:
    """Law: a name mutmut does not know gets no entry (``mutmut show`` fails on it)."""
    assert diffs(project, ["pkg.calc.x_nowhere__mutmut_1"]) == {}
