"""The commands are registered by a call after each function, never decorated (so mutmut measures them)."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import typer.main

import devs_crash_cli
from devs_crash_cli.app import COMMAND_MODULES, _register, app

PACKAGE = Path(devs_crash_cli.__file__).parent

# The commands in their `devs-crash --help` order, copied from that help before the
# decorators were replaced by calls (the order is the registration order, which the help keeps).
COMMANDS = (
    *("demo", "run", "validate", "vehicles", "maps", "sweep", "sweep-plot", "replay"),
    *("plot", "export", "paper", "export-xosc", "import-xosc", "check-xosc", "trace"),
    *("teach", "ncap", "reconstruct"),
)


def _is_app_command(node: ast.expr) -> bool:
    """Whether ``node`` is ``app.command`` or ``app.command(...)``."""
    target = node.func if isinstance(node, ast.Call) else node
    return ast.unparse(target) == "app.command"


def _registrations() -> list[tuple[str, str]]:
    """Every ``app.command(...)(function)`` call in the package, in import order: (name, function)."""
    found: list[tuple[str, str]] = []
    for module in ("app", *COMMAND_MODULES):
        tree = ast.parse((PACKAGE / f"{module}.py").read_text(encoding="utf-8"))
        for stmt in tree.body:
            if not (isinstance(stmt, ast.Expr) and isinstance(stmt.value, ast.Call)):
                continue
            call = stmt.value
            if isinstance(call.func, ast.Call) and _is_app_command(call.func):
                (function,) = call.args
                assert isinstance(function, ast.Name)
                named = [ast.literal_eval(a) for a in call.func.args]
                named += [ast.literal_eval(k.value) for k in call.func.keywords if k.arg == "name"]
                name = str(named[0]) if named else function.id.replace("_", "-")
                found.append((name, function.id))
    return found


def test_no_function_is_decorated_with_app_command() -> None:
    """Rule: no function in devs_crash_cli carries ``@app.command``; mutmut 3.10 skips decorated functions."""
    decorated = []
    for path in sorted(PACKAGE.glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            functions = ast.FunctionDef | ast.AsyncFunctionDef
            if isinstance(node, functions) and any(map(_is_app_command, node.decorator_list)):
                decorated.append(f"{path.name}:{node.lineno} {node.name}")
    assert decorated == []


def test_every_command_is_registered_once_by_a_call_in_help_order() -> None:
    """Rule: the calls in the sources register exactly the 18 commands, in the help's order."""
    assert [name for name, _ in _registrations()] == list(COMMANDS)


def test_the_cli_lists_all_its_commands() -> None:
    """Rule: the typer app (what ``--help`` lists) has the 18 commands, each the function registered."""
    _register()
    group = typer.main.get_command(app)
    assert isinstance(group, typer.core.TyperGroup)
    assert sorted(group.commands) == sorted(COMMANDS)
    registered = dict(_registrations())
    for name, command in group.commands.items():
        assert command.callback is not None
        assert command.callback.__name__ == registered[name]


def test_a_fresh_cli_lists_them_in_help_order() -> None:
    """Rule: ``main()`` imports the command modules in order, so a fresh process lists the help's order.

    In a child process: in this one, other tests may have imported a command module first.
    """
    code = (
        "import typer.main\n"
        "from devs_crash_cli.app import _register, app\n"
        "_register()\n"
        "print(' '.join(typer.main.get_command(app).commands))\n"
    )
    listed = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout
    assert listed.split() == list(COMMANDS)
