"""The fit: the paper demo's speeds come back from its rest positions; forward runs round-trip exactly."""

from __future__ import annotations

import pytest
from recon_cases import DEMO_CASE

from benchmarks.reconstruct import exact_case
from coupled_models import DEMO_SCENARIO, load_scenario, run_scenario
from reconstruction import fit, load_case

pytestmark = pytest.mark.slow


def test_paper_demo_speeds_recovered() -> None:
    """From the paper demo's rest positions both impact speeds come back within 1 km/h.

    Done-when of issue 12. The answers are the demo's own (paper_demo.toml: 60 km/h; the
    Morning's speed in the demo's collision record), and the evidence is the demo's rest
    record, so the test fails if the demo or the fit drifts.
    """
    demo = run_scenario(load_scenario(DEMO_SCENARIO), frames=False, safety=False)
    truth = {v["ID"]: v["speed"] * 3.6 for v in demo["collisions"][0]["vehicles"]}
    case = load_case(DEMO_CASE)
    rest = {r["ID"]: r for r in demo["rest"]}
    for r in case.evidence.rest:  # the example file holds the demo's rest record
        assert (r.x, r.y, r.heading) == pytest.approx(
            (rest[r.vehicle]["x"], rest[r.vehicle]["y"], rest[r.vehicle]["steering"]), abs=1e-5
        )
    best = fit(case)
    got = case.values(best.x)
    assert got["vehicles.gv80.speed_kmh"] == pytest.approx(truth["gv80"], abs=1.0)
    assert got["vehicles.morning.speed_kmh"] == pytest.approx(truth["morning"], abs=1.0)


@pytest.mark.parametrize("k", [0, 1, 2])
def test_noise_free_round_trip(k: int) -> None:
    """reconstruct(forward(θ)) = θ: noise-free rest positions give the speeds within 1 km/h.

    A random forward run: random crossing routes and cars, speeds in 20–100 km/h, a random
    offset.
    """
    case, truth, run = exact_case(42, k)
    assert run["collisions"] and len(run["rest"]) == 2
    best = fit(case)
    assert best.x[0] == pytest.approx(truth[0], abs=1.0)
    assert best.x[2] == pytest.approx(truth[2], abs=1.0)


def test_local_search_leaves_a_wrong_tooth() -> None:
    """The local search steps from a tooth of the comb to the true one (noise-free case).

    Round-trip case 123 (benchmarks.reconstruct, seed 0): the global stage and its polish
    ended at (59.15, 3.72, 67.40) with cost 21.1 (recorded by the 200-case round trip of
    2026-12-24), 4.6 and 2.8 km/h from the truth, which reproduces the rest positions
    exactly. ``refine`` from that fit recovers both speeds within 1 km/h and never returns a
    higher cost than the fit it starts from.
    """
    from reconstruction import Fit, refine, residuals

    case, truth, _ = exact_case(0, 123)
    start = (59.15481537753451, 3.72344161552189, 67.39842503904003)
    r = residuals(case, start)
    old = Fit(start, 0.5 * float(r @ r), tuple(r), 0)
    assert old.cost > 20.0  # the recorded wrong tooth
    new = refine(case, old)
    assert new.cost <= old.cost
    assert new.x[0] == pytest.approx(truth[0], abs=1.0)
    assert new.x[2] == pytest.approx(truth[2], abs=1.0)


def test_distinct_basins_polished_find_the_true_tooth() -> None:
    """Round-trip case 81: the true basin is the global search's fourth distinct one.

    Before the polish of several basins, the fit stopped at (40.44, −2.56, 77.44), cost 3.38,
    1.5 and 3.5 km/h off (the 200-case round trip of 2026-12-24, recorded in
    docs/guides/reconstruction.md), and the local search around it did not leave that tooth.
    The truth is the forward run's own speeds, which reproduce the rest positions exactly.
    """
    case, truth, _ = exact_case(0, 81)
    best = fit(case)
    assert best.x[0] == pytest.approx(truth[0], abs=1.0)
    assert best.x[2] == pytest.approx(truth[2], abs=1.0)


def test_narrower_local_search_finds_the_tooth_next_door() -> None:
    """Round-trip case 142: the ±10 % local search left a tooth 1.35 km/h off; ±2 % finds it.

    The fit with the distinct basins and the ±10 % local search (the 200-case round trip of
    the evening of 2026-12-24) stopped at (62.48, −0.742, 70.83), cost 1.87: the evidence
    reproduced within 1 sigma, so no restart, and 1.35 km/h from the truth (63.83, the
    forward run's own speed, which reproduces the rest positions exactly). ``refine`` with
    ``ZOOM_WIDTH`` from there, the step ``fit`` now takes, recovers both speeds.
    """
    from reconstruction import Fit, refine, residuals
    from reconstruction.fit import ZOOM_WIDTH

    case, truth, _ = exact_case(0, 142)
    start = (62.482148171116116, -0.7415010172767806, 70.83429330990604)
    r = residuals(case, start)
    old = Fit(start, 0.5 * float(r @ r), tuple(r), 0)
    assert old.cost == pytest.approx(1.867, abs=0.01)  # the recorded tooth
    new = refine(case, old, width=ZOOM_WIDTH)
    assert new.cost <= old.cost
    assert new.x[0] == pytest.approx(truth[0], abs=1.0)
    assert new.x[2] == pytest.approx(truth[2], abs=1.0)
