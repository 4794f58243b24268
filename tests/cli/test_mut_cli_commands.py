"""The command bodies that mutmut measures since round 4: maps, trace, teach, paper, check-xosc.

In-process (``main([...])``), so mutmut maps each test to the command it runs. Each test says
where its answer comes from: a shipped file, the paper's tables, a known Classic / Parallel
DEVS difference, or the message the command documents.
"""

from __future__ import annotations

import json
from pathlib import Path

import attrs
import pytest

from coupled_models.paper import TABLES
from devs_crash_cli import main

ROOT = Path(__file__).resolve().parents[2]

# maps/straight_road.txt's header: 1 m cells, 120 x 21, its two routes and stop lines.
STRAIGHT_ROAD = """{
  "cell_size": 1.0,
  "cols": 120,
  "lights": {},
  "name": "straight_road",
  "routes": {
    "east_west": [
      [
        120.0,
        12.25
      ],
      [
        0.0,
        12.25
      ]
    ],
    "west_east": [
      [
        0.0,
        8.75
      ],
      [
        120.0,
        8.75
      ]
    ]
  },
  "rows": 21,
  "stops": {
    "east_west": 54.0,
    "west_east": 57.0
  }
}
"""


def test_maps_shows_one_map_as_sorted_json_indented_by_two(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """Known answer: maps/straight_road.txt's header (routes, stops, cell size), keys sorted."""
    assert main(["maps", "straight_road"]) == 0
    assert capsys.readouterr().out == STRAIGHT_ROAD


def test_trace_classic_selects_one_imminent_model(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """Known answer: at t = 4, Classic DEVS selects one imminent model (a second micro-step).

    tests/kernel/test_teach_page.py's GPT at t = 4: Parallel DEVS runs the processor's
    confluent transition there; Classic DEVS gives it an external transition and finishes
    the job in a second micro-step.
    """
    monkeypatch.chdir(ROOT)
    assert main(["trace", "examples.gpt:GPT", "-u", "5"]) == 0
    parallel = capsys.readouterr().out
    assert main(["trace", "examples.gpt:GPT", "-u", "5", "--classic"]) == 0
    classic = capsys.readouterr().out
    assert "gpt.proc: confluent transition (δcon), e = 1.0" in parallel
    assert "t = 4.0  (micro-step 1)" not in parallel
    assert "gpt.proc: confluent transition" not in classic
    assert "gpt.proc: external transition (δext), e = 1.0" in classic
    assert "t = 4.0  (micro-step 1)" in classic


def test_teach_stops_after_max_transitions_and_shows_the_states(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """Rule: ``--max-transitions`` ends the runs; the page shows the models' states.

    3 instants each, not the 5 and 6 of ``-u 5`` (tests/kernel/test_teach_page.py).
    """
    monkeypatch.chdir(ROOT)
    out = tmp_path / "gpt.html"
    assert main(["teach", "examples.gpt:GPT", "-u", "5", "--max-transitions", "7", "-o", str(out)]) == 0  # fmt: skip
    assert capsys.readouterr().out == (
        f"wrote {out} (Parallel DEVS: 3 instants, Classic DEVS: 3 instants)\n"
    )
    assert main(["teach", "examples.gpt:GPT", "--max-transitions", "7", "-o", str(out)]) == 0
    assert capsys.readouterr().out == (
        f"wrote {out} (Parallel DEVS: 3 instants, Classic DEVS: 3 instants)\n"
    )
    page = out.read_text(encoding="utf-8")
    assert "ProcState(job=1, sigma=3.0)" in page  # the processor's state after its first job
    assert "<title>Teaching view: examples.gpt:GPT</title>" in page  # the model as given


def test_teach_refusals_whole(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """Rule: each bad option exits 2 with its whole message (the command's documented words)."""
    monkeypatch.chdir(ROOT)
    out = tmp_path / "gpt.html"
    cases = [
        (
            ["-u", "3", "-e", "nope"],
            "--engine: unknown engine 'nope' (known: realtime, reference, simpy)",
        ),
        ([], "give --until or --max-transitions: a model need not stop by itself"),
        (["-u", "3", "--depth", "-1"], "--depth must be >= 0 (got -1)"),
    ]
    for extra, message in cases:
        assert main(["teach", "examples.gpt:GPT", "-o", str(out), *extra]) == 2
        assert capsys.readouterr().err == f"devs-crash: error: {message}\n"
    message = "--engine: unknown engine 'nope' (known: realtime, reference, simpy)"
    assert main(["trace", "examples.gpt:GPT", "-u", "3", "-e", "nope"]) == 2
    assert capsys.readouterr().err == f"devs-crash: error: {message}\n"
    assert main(["teach", "examples.gpt:GPT", "-u", "3", "--depth", "0", "-o", str(out)]) == 0
    assert list(tmp_path.iterdir()) == [out]


def _mismatch(monkeypatch: pytest.MonkeyPatch, rows: tuple[int, ...]) -> None:
    """Make Table 5 claim a collision in ``rows`` (1-based), as test_paper.py does for one."""
    table = list(TABLES[5])
    for r in rows:
        table[r - 1] = attrs.evolve(table[r - 1], collision=True)
    monkeypatch.setitem(TABLES, 5, tuple(table))


def test_paper_names_every_row_that_differs(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """Rule: the last line lists the rows that differ, ", "-separated; exit 1."""
    _mismatch(monkeypatch, (1, 2))
    with pytest.raises(SystemExit) as stop:
        main(["paper", "--table", "5"])
    assert stop.value.code == 1
    assert capsys.readouterr().out.splitlines()[-1] == (
        "2 of 5 rows differ from the paper: Table 5 row 1, Table 5 row 2"
    )


def test_paper_json_names_the_engine_and_the_match(capsys: pytest.CaptureFixture[str]) -> None:
    """Rule: ``--json`` prints exactly the rows, whether all match, and the engine asked."""
    assert main(["paper", "--table", "6", "--json", "-e", "reference"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert sorted(out) == ["engine", "match", "rows"]
    assert (out["engine"], out["match"], len(out["rows"])) == ("reference", True, 5)


def test_paper_takes_both_detectors_by_name(capsys: pytest.CaptureFixture[str]) -> None:
    """Rule: ``--detector sat`` and ``paper`` are accepted; sat prints the default's table.

    sat is the default's rule (true rectangles); the paper's statuses hold with either.
    """
    assert main(["paper", "--table", "5"]) == 0
    default = capsys.readouterr().out
    assert main(["paper", "--table", "5", "--detector", "sat"]) == 0
    assert capsys.readouterr().out == default
    assert main(["paper", "--table", "5", "--detector", "paper"]) == 0
    centres = capsys.readouterr().out.splitlines()
    assert centres[-1] == "all 5 rows match the paper"
    # the centre rule fires later than the rectangles touch (test_paper.py's
    # test_centre_rule_never_fires_before_the_rectangles_touch): row 4 at 19.677 s, not 19.558
    assert centres[4] == (
        "    5   4         60   0.20            60   0.00   True  True   19.677     0.000  "
        "gv80 3 RIGHT, morning 11 LEFT_FRONT"
    )
    assert default.splitlines()[4].split()[8] == "19.558"


def test_check_xosc_prints_each_finding_then_refuses(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Rule: every finding is printed on its own line, then exit 2 counting them.

    The broken file is test_interop_export.py's: an action naming an entity that does not exist.
    """
    from coupled_models import load_scenario
    from interop.xosc import export_scenario

    scenario = load_scenario(ROOT / "coupled_models" / "scenarios" / "paper_demo.toml")
    xosc_path, _ = export_scenario(scenario, tmp_path)
    bad = tmp_path / "bad.xosc"
    text = xosc_path.read_text(encoding="utf-8")
    bad.write_text(text.replace('entityRef="morning"', 'entityRef="nobody"'), encoding="utf-8")
    assert main(["check-xosc", str(bad)]) == 2
    captured = capsys.readouterr()
    rule = (
        "ERROR check_asam_xosc_reference_control_resolvable_entity_references: Entity not "
        "declared among Entities but referred in an entityRef attribute /OpenSCENARIO/Storyboard/"
    )
    where = [  # the three places the demo's export names the Morning
        "Init/Actions/Private[2]",
        "Story/Act/ManeuverGroup/Actors/EntityRef",
        "StopTrigger/ConditionGroup[1]/Condition/ByEntityCondition/TriggeringEntities/EntityRef[2]",
    ]
    assert captured.out == "".join(f"{rule}{w}\n" for w in where)
    assert captured.err == f"devs-crash: error: {bad}: 3 finding(s)\n"
    assert main(["check-xosc", str(xosc_path)]) == 0
    assert capsys.readouterr().out == f"{xosc_path}: no issues\n"
    assert main(["check-xosc", str(tmp_path / "none.xosc")]) == 2
    assert capsys.readouterr().err == f"devs-crash: error: {tmp_path / 'none.xosc'}: no such file\n"


def test_paper_json_is_sorted_and_indented_by_two(capsys: pytest.CaptureFixture[str]) -> None:
    """Rule (the command's format): ``--json`` prints sorted keys indented by two spaces."""
    assert main(["paper", "--table", "5", "--json"]) == 0
    text = capsys.readouterr().out
    assert text == json.dumps(json.loads(text), indent=2, sort_keys=True) + "\n"
    assert text.startswith('{\n  "engine": "simpy",\n  "match": true,\n  "rows": [\n')


def test_paper_gap_must_be_a_png(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Rule (checks.output_file): ``--gap`` names a .png; anything else exits 2 before running."""
    svg = tmp_path / "g.svg"
    assert main(["paper", "--table", "6", "--gap", str(svg)]) == 2
    assert capsys.readouterr().err == (
        f"devs-crash: error: --gap {svg}: the file name must end in .png\n"
    )
    assert list(tmp_path.iterdir()) == []


def test_teach_one_formalism_runs_only_that_one(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """Rule: ``-f parallel`` / ``-f classic`` run one formalism (5 and 6 instants to t = 5)."""
    monkeypatch.chdir(ROOT)
    out = tmp_path / "gpt.html"
    for formalism, said in (("parallel", "Parallel DEVS: 5"), ("classic", "Classic DEVS: 6")):
        assert main(["teach", "examples.gpt:GPT", "-u", "5", "-f", formalism, "-o", str(out)]) == 0
        assert capsys.readouterr().out == f"wrote {out} ({said} instants)\n"


def test_paper_gap_figure_is_of_the_detector_asked(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Rule: ``--gap`` re-runs the rows with the detector asked; the same options, the same bytes.

    The centre rule's collision row stops later, so its curve differs.
    """
    sat, again, centres = tmp_path / "s.png", tmp_path / "s2.png", tmp_path / "c.png"
    assert main(["paper", "--table", "5", "--gap", str(sat)]) == 0
    assert main(["paper", "--table", "5", "--gap", str(again)]) == 0
    assert main(["paper", "--table", "5", "--gap", str(centres), "--detector", "paper"]) == 0
    assert capsys.readouterr().out.splitlines()[-1] == f"wrote {centres}"
    assert sat.read_bytes() == again.read_bytes() != centres.read_bytes()


def test_ncap_runs_the_three_car_to_car_rear_tests_by_default(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """Rule (its --help): no test named runs CCRs, CCRm and CCRb, in that order.

    As ``ncap ccrs ccrm ccrb`` does (9, 11 and 4 points: test_mut_commands_ncap.py's matrices).
    """
    assert main(["ncap", "--json"]) == 0
    rows = capsys.readouterr().out
    assert [r["kind"] for r in json.loads(rows)] == ["ccrs"] * 9 + ["ccrm"] * 11 + ["ccrb"] * 4
    assert main(["ncap", "ccrs", "ccrm", "ccrb", "--json"]) == 0
    assert capsys.readouterr().out == rows


def test_check_xosc_prints_the_xsd_errors_before_the_checkers(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Rule: the XSD's findings, then the checkers'; both kept (an attribute the schema lacks)."""
    from coupled_models import load_scenario
    from interop.xosc import export_scenario

    scenario = load_scenario(ROOT / "coupled_models" / "scenarios" / "paper_demo.toml")
    xosc_path, _ = export_scenario(scenario, tmp_path)
    bad = tmp_path / "bad.xosc"
    text = xosc_path.read_text(encoding="utf-8")
    bad.write_text(text.replace("<Storyboard>", '<Storyboard bogus="1">', 1), encoding="utf-8")
    assert main(["check-xosc", str(bad)]) == 2
    captured = capsys.readouterr()
    assert captured.out == (
        "XSD: /OpenSCENARIO/Storyboard: 'bogus' attribute not allowed for element\n"
        "ERROR check_asam_xosc_xml_valid_schema: Input file does not follow its version schema\n"
    )
    assert captured.err.splitlines()[-1] == f"devs-crash: error: {bad}: 2 finding(s)"
