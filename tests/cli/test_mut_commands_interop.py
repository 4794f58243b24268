"""The OpenSCENARIO commands' output folder (``devs_crash_cli/commands_interop.py``: ``_folder``).

Rules from its docstring: the ``--output`` folder is checked writable (a file, a missing
parent: exit 2 naming ``--output``), made when missing, and kept when it exists.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from coupled_models import DEMO_SCENARIO
from devs_crash_cli import main
from devs_crash_cli.app import UsageProblem
from devs_crash_cli.commands_interop import _folder


def test_an_existing_folder_is_kept(tmp_path: Path) -> None:
    """Rule: an existing folder is used as it is (its files stay), and returned."""
    (tmp_path / "keep.txt").write_text("x", encoding="utf-8")
    assert _folder(tmp_path) == tmp_path
    assert [p.name for p in tmp_path.iterdir()] == ["keep.txt"]


def test_a_missing_folder_is_made(tmp_path: Path) -> None:
    """Rule: a folder that is not there yet (its parent is) is made, and returned."""
    new = tmp_path / "out"
    assert _folder(new) == new
    assert new.is_dir()


def test_a_file_or_a_missing_parent_is_refused(tmp_path: Path) -> None:
    """Rule: a file, or a folder two levels down: the --output option and the path named."""
    file = tmp_path / "f.xosc"
    file.write_text("", encoding="utf-8")
    with pytest.raises(UsageProblem) as err:
        _folder(file)
    assert str(err.value) == f"--output {file}: cannot write here: it is a file, not a folder"
    deep = tmp_path / "a" / "b"
    with pytest.raises(UsageProblem) as err:
        _folder(deep)
    assert str(err.value).startswith(f"--output {deep}: ")
    assert not (tmp_path / "a").exists()


def test_export_into_a_new_folder(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Rule: ``export-xosc -o NEW`` makes NEW and writes the scenario and its map there."""
    out = tmp_path / "xosc"
    assert main(["export-xosc", str(DEMO_SCENARIO), "-o", str(out)]) == 0
    assert capsys.readouterr().out.splitlines() == [
        f"wrote {out / 'paper_demo.xosc'}",
        f"wrote {out / 'paper_intersection.xodr'}",
    ]
    assert sorted(p.name for p in out.iterdir()) == ["paper_demo.xosc", "paper_intersection.xodr"]
    assert main(["export-xosc", str(DEMO_SCENARIO), "-o", str(out)]) == 0  # again: kept
