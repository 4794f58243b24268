"""Commands ``export-xosc``, ``import-xosc`` and ``check-xosc``: OpenSCENARIO / OpenDRIVE exchange."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from coupled_models import load_scenario, run_scenario

from .app import UsageProblem, app
from .checks import output_folder
from .commands_run import summary_lines

# Each command is a plain function registered after it with ``app.command()(f)``, not
# decorated: mutmut never mutates a decorated function (see ``app.py``).
__all__: list[str] = []


def _folder(path: Path) -> Path:
    """The ``--output`` folder, checked writable (a file, a missing parent, no permission: exit 2)."""
    output_folder("--output", path)
    path.mkdir(exist_ok=True)
    return path


def export_xosc(
    scenario: Annotated[Path, typer.Argument(help="Scenario file (TOML).")],
    output: Annotated[
        Path, typer.Option("--output", "-o", help="Folder for the .xosc and .xodr files.")
    ] = Path("."),
) -> None:
    """Write a scenario as OpenSCENARIO 1.2 (.xosc) with its map as OpenDRIVE 1.7 (.xodr)."""
    from interop.xosc import export_scenario

    sc = load_scenario(scenario)
    xosc_path, xodr_path = export_scenario(sc, _folder(output))
    typer.echo(f"wrote {xosc_path}")
    typer.echo(f"wrote {xodr_path}")


app.command("export-xosc")(export_xosc)


def import_xosc(
    file: Annotated[Path, typer.Argument(help="OpenSCENARIO file (.xosc).")],
    output: Annotated[
        Path, typer.Option("--output", "-o", help="Folder for the scenario, map and catalog.")
    ] = Path("."),
    run: Annotated[
        bool, typer.Option("--run", help="Also simulate it and print a summary.")
    ] = False,
) -> None:
    """Translate an OpenSCENARIO file (and its OpenDRIVE map) into a scenario you can run."""
    from interop.xosc_import import import_xosc as do_import

    if not file.is_file():
        raise UsageProblem(f"{file}: no such file")
    written = do_import(file, _folder(output))
    for path in written:
        typer.echo(f"wrote {path}")
    if run:
        for line in summary_lines(run_scenario(load_scenario(written[0]), frames=False)):
            typer.echo(line)


app.command("import-xosc")(import_xosc)


def check_xosc(
    file: Annotated[
        Path, typer.Argument(help="An OpenSCENARIO (.xosc) or OpenDRIVE (.xodr) file.")
    ],
) -> None:
    """Run the ASAM quality checkers (and the XSD) on a file; exit 2 if they find anything."""
    from interop.qc import check_xodr, check_xosc, xsd_errors

    if not file.is_file():
        raise UsageProblem(f"{file}: no such file")
    findings = [f"XSD: {e}" for e in xsd_errors(file)]
    check = check_xodr if file.suffix == ".xodr" else check_xosc
    findings += [f"{f.level} {f.checker}: {f.description} {f.where}".rstrip() for f in check(file)]
    for line in findings:
        typer.echo(line)
    if findings:
        raise UsageProblem(f"{file}: {len(findings)} finding(s)")
    typer.echo(f"{file}: no issues")


app.command("check-xosc")(check_xosc)
