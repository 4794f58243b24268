"""``load_model`` of ``devs_crash_cli/commands_trace.py``: a ``MODULE:FACTORY`` spec to a model.

Every rule of its docstring from both sides, each refusal with its whole message (the
``trace`` and ``teach`` commands print it after ``devs-crash: error:`` and exit 2). The
models are the repository's examples and small modules written into a temporary folder
that is the current directory (``load_model`` imports from there first).
"""

from __future__ import annotations

import sys
import textwrap
from pathlib import Path

import pytest

from devs_crash import Model
from devs_crash_cli import main
from devs_crash_cli.app import UsageProblem
from devs_crash_cli.commands_trace import load_model

ROOT = Path(__file__).resolve().parents[2]

MODELS = '''\
"""Factories for load_model's tests."""
from examples.gpt import GPT
from examples.traffic_light import Light

ready = Light("ready")
number = 3


def make():
    return Light("made")


def text():
    return "not a model"


def needs(period):
    return GPT(period)


class Box:
    class Inner:
        light = Light("inner")


class Named(Light):
    pass


class Broken(Light):
    def __init__(self, name, colour):
        super().__init__(name)
'''


@pytest.fixture
def here(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> str:
    """A module of factories, with a name of its own, in a temporary current directory."""
    name = f"mut_models_{tmp_path.name.replace('-', '_')}"
    (tmp_path / f"{name}.py").write_text(textwrap.dedent(MODELS), encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(sys, "path", [str(ROOT), *[p for p in sys.path if p != str(tmp_path)]])
    return name


def _refused(spec: str) -> str:
    with pytest.raises(UsageProblem) as err:
        load_model(spec)
    return str(err.value)


@pytest.mark.parametrize("spec", ["examples.gpt", ":GPT", "examples.gpt:", ":"])
def test_a_malformed_spec(spec: str) -> None:
    """Rule: a module, a colon and a factory, none empty; else the expected form is named."""
    assert _refused(spec) == f"{spec!r}: expected MODULE:FACTORY, e.g. examples.gpt:GPT"


def test_a_missing_module_is_named() -> None:
    """Rule: the module that could not be imported is named (the missing part of a dotted one)."""
    assert (
        _refused("no_such_mod_q:GPT") == "'no_such_mod_q:GPT': no module 'no_such_mod_q' to import"
    )
    assert (
        _refused("examples.no_such_q:GPT")
        == "'examples.no_such_q:GPT': no module 'examples.no_such_q' to import"
    )


def test_the_first_colon_splits(here: str) -> None:
    """Rule: the module is everything before the first colon (a second one belongs to the name)."""
    assert _refused("examples.gpt:GPT:x") == (
        "'examples.gpt:GPT:x': module 'examples.gpt' has no 'GPT:x'"
    )


def test_a_missing_name_is_named(here: str) -> None:
    """Rule: a missing factory (or a missing part of a dotted one) names the whole factory."""
    assert (
        _refused("examples.gpt:Nope") == "'examples.gpt:Nope': module 'examples.gpt' has no 'Nope'"
    )
    assert (
        _refused(f"{here}:Box.Outer") == f"'{here}:Box.Outer': module '{here}' has no 'Box.Outer'"
    )


def test_models_and_factories(here: str) -> None:
    """Rule: a model is taken as is; a callable is called; a dotted factory is followed."""
    ready = load_model(f"{here}:ready")
    module = sys.modules[here]
    assert ready is module.ready
    made = load_model(f"{here}:make")
    assert isinstance(made, Model) and made.name == "made"
    assert load_model(f"{here}:Box.Inner.light") is module.Box.Inner.light
    gpt = load_model("examples.gpt:GPT")
    assert type(gpt).__name__ == "GPT" and gpt.name == "gpt"


def test_a_model_class_needing_a_name_gets_its_own_in_lower_case(here: str) -> None:
    """Rule: ``examples.traffic_light:Light`` is ``Light("light")``; a subclass gets its own name."""
    light = load_model("examples.traffic_light:Light")
    assert type(light).__name__ == "Light" and light.name == "light"
    assert load_model(f"{here}:Named").name == "named"


def test_a_factory_that_fails_when_called(here: str) -> None:
    """Rule: a function that needs arguments: its TypeError is shown.

    A model class that needs more than a name fails on the second call (with its name), as
    Python says.
    """
    assert _refused(f"{here}:needs") == (
        f"'{here}:needs': calling needs() failed: needs() missing 1 required positional "
        "argument: 'period'"
    )
    with pytest.raises(TypeError, match="colour"):
        load_model(f"{here}:Broken")


@pytest.mark.parametrize(("attr", "kind"), [("number", "int"), ("text", "str")])
def test_something_that_is_no_model(here: str, attr: str, kind: str) -> None:
    """Rule: neither a model nor a callable giving one: the type got is named."""
    assert _refused(f"{here}:{attr}") == (
        f"'{here}:{attr}': {attr} must be a model or make one when called without arguments "
        f"(got {kind})"
    )


def test_the_current_directory_is_searched_first_once(here: str, tmp_path: Path) -> None:
    """Rule: the current directory goes to the front of the import path, and only once."""
    assert str(tmp_path) not in sys.path
    load_model(f"{here}:ready")
    assert sys.path[0] == str(tmp_path)
    load_model(f"{here}:make")
    assert sys.path.count(str(tmp_path)) == 1


def test_trace_prints_the_refusal(capsys: pytest.CaptureFixture[str]) -> None:
    """Rule: ``devs-crash trace`` with a bad spec: exit 2, the whole message, nothing traced."""
    assert main(["trace", "examples.gpt:Nope", "--until", "1"]) == 2
    out = capsys.readouterr()
    assert out.out == ""
    assert out.err == (
        "devs-crash: error: 'examples.gpt:Nope': module 'examples.gpt' has no 'Nope'\n"
    )
