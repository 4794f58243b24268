"""The typer application and ``main()``: bad input exits 2 with one line, internal faults exit 1."""

from __future__ import annotations

import importlib
import signal
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from types import FrameType

import typer
from typer.exceptions import TyperException

from devs_crash import DevsCrashError

app = typer.Typer(
    name="devs-crash",
    help="Vehicle crash simulation with the DEVS formalism (the paper's simulator and more).",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)

COMMAND_MODULES = (
    "commands_run",
    "commands_sweep",
    "commands_replay",
    "commands_plot",
    "commands_paper",
    "commands_interop",
    "commands_trace",
    "commands_teach",
    "commands_ncap",
    "commands_reconstruct",
)
"""Modules that add commands to ``app`` when imported (a missing one is skipped)."""

# The command modules register each command with a call after its function,
# ``app.command()(demo)`` or ``app.command("export-xosc")(export_xosc)``, never with the
# ``@app.command()`` decorator: mutmut 3.10 skips every decorated function ("ignore decorated
# functions" in its file_mutation.py), so a decorated command body would never be measured.
# The registration order is the order of ``--help``. tests/cli/test_cli_registration.py
# keeps it so.


class UsageProblem(Exception):
    """Bad input found by a command itself (a path, a value): exit code 2."""


class Interrupted(KeyboardInterrupt):
    """SIGTERM (or SIGINT) arrived: unwinds like Ctrl-C, so every cleanup path runs; exit 128 + signal."""

    def __init__(self, signum: int) -> None:
        super().__init__(signal.Signals(signum).name)
        self.exit_code = 128 + signum


@contextmanager
def _signals_unwind() -> Iterator[list[int]]:
    """While the CLI runs, SIGTERM and SIGINT raise ``Interrupted`` (so every cleanup runs).

    Yields:
        The signals that arrived, in order (click and typer turn the exception into an exit
        code of 130 whatever the signal was; this list tells 143 from 130).
    """
    seen: list[int] = []

    def handler(signum: int, frame: FrameType | None) -> None:
        seen.append(signum)
        raise Interrupted(signum)

    try:
        old = {
            sig: signal.signal(sig, handler)
            for sig in (signal.SIGTERM, signal.SIGINT)
            if signal.getsignal(sig) is not signal.SIG_IGN  # a background job ignores Ctrl-C
        }
    except ValueError:  # not the main thread: leave signals alone
        yield seen
        return
    try:
        yield seen
    finally:
        for sig, previous in old.items():
            signal.signal(sig, previous)


def interrupt_code(exc: BaseException | None, seen: list[int]) -> int:
    """The exit code of an interrupt: 128 + the signal (143 for SIGTERM, 130 for Ctrl-C)."""
    if seen:
        return 128 + seen[0]
    node = exc
    while node is not None:
        code = getattr(node, "exit_code", None)
        if isinstance(node, KeyboardInterrupt) and isinstance(code, int):
            return code
        node = node.__cause__ or node.__context__
    return 128 + signal.SIGINT


def _interrupted(exc: BaseException | None, seen: list[int]) -> int:
    code = interrupt_code(exc, seen)
    what = "SIGTERM" if code == 128 + signal.SIGTERM else "Ctrl-C"
    print(f"devs-crash: interrupted ({what}); nothing half-written was left", file=sys.stderr)
    return code


def _register() -> None:
    for name in COMMAND_MODULES:
        try:
            importlib.import_module(f"{__package__}.{name}")
        except ModuleNotFoundError as exc:
            if exc.name != f"{__package__}.{name}":
                raise


def main(argv: list[str] | None = None) -> int:
    """Run the CLI; return (and, as a script, exit with) 0, 1, 2, or 130 / 143 if interrupted."""
    _register()
    seen: list[int] = []
    try:
        with _signals_unwind() as seen:
            returned = app(args=argv, standalone_mode=False)
    except typer.Exit as exc:
        code = int(exc.exit_code)
    except TyperException as exc:  # usage errors (unknown option, missing argument, …)
        fmt = getattr(exc, "format_message", None)
        message = fmt() if callable(fmt) else str(exc)
        if message:  # no arguments at all: click has printed the help, there is no error to add
            print(f"devs-crash: error: {message} (see --help)", file=sys.stderr)
        code = int(getattr(exc, "exit_code", 2)) or 2
    except (typer.Abort, KeyboardInterrupt) as exc:  # click turns Ctrl-C into Abort
        code = _interrupted(exc, seen)
    except (DevsCrashError, UsageProblem, OSError) as exc:
        print(f"devs-crash: error: {exc}", file=sys.stderr)
        code = 2
    except Exception as exc:  # an internal fault: say so, still without a traceback wall
        print(f"devs-crash: internal error ({type(exc).__name__}): {exc}", file=sys.stderr)
        code = 1
    else:  # with standalone_mode=False click returns typer.Exit's code instead of raising
        code = returned if isinstance(returned, int) else 0
        if seen:  # typer turned the interrupt into a plain exit code 130
            code = _interrupted(None, seen)
    if argv is None:
        sys.exit(code)
    return code
