"""vru_impact.resolve: which of a pair the record is about, its fields, and its JSON whole.

Answers by hand from ``resolve``'s docstring (the record is about the road user; of two, the
pedestrian, else the slower one; its ``vehicle`` is the other) and the plastic point-mass
impact (both leave at (m1 v1 + m2 v2) / (m1 + m2)); the throw is Searle's
v² / (2 μ g) flat and (1 + μ²) times that at the worst angle (Searle & Searle 1983, SAE
831622, as ``searle_throw`` cites). The bodies' specs are the catalog's own entries.
"""

from __future__ import annotations

import pytest

from atomic_models import get_vehicle
from atomic_models.physics.impact import ImpactMode
from atomic_models.physics.rigid_body import RigidBody
from atomic_models.physics.vru_impact import GRAVITY, VruImpact, resolve

CAR = get_vehicle("bmw_320i")
WALKER = get_vehicle("euroncap_pedestrian_adult")
RIDER = get_vehicle("euroncap_bicyclist_adult")
EAST = (1.0, 0.0)


def body(mass: float, x: float, vx: float) -> RigidBody:
    """A body at (x, 0) moving along x at ``vx`` m/s."""
    return RigidBody(mass, mass * 0.05, (x, 0.0), (vx, 0.0), 90.0, 0.0)


def test_a_car_into_a_pedestrian_either_order() -> None:
    """2000 kg at 10 m/s into 80 kg at rest: the pedestrian leaves at 20000 / 2080 m/s."""
    impact, record = resolve(
        ("car", "ped"), (CAR, WALKER), (body(2000, 0, 10), body(80, 2, 0)), (1.0, 0.0), EAST
    )
    assert impact is not None and impact.point == (1.0, 0.0)
    assert (impact.mode, impact.critical_ratio) == (ImpactMode.FULL, 0.0)  # its docstring
    assert record == VruImpact("ped", "pedestrian", "car", 10.0, pytest.approx(20000 / 2080))
    impact, record = resolve(
        ("ped", "car"), (WALKER, CAR), (body(80, 2, 0), body(2000, 0, 10)), (1.0, 0.0), (-1, 0)
    )
    assert impact is not None
    assert record == VruImpact("ped", "pedestrian", "car", 10.0, pytest.approx(20000 / 2080))


def test_of_a_pedestrian_and_a_cyclist_the_record_is_about_the_pedestrian() -> None:
    """A 100 kg cyclist at 5 m/s into a standing 80 kg pedestrian (slower, but so either way)."""
    for order in (0, 1):
        ids, specs = ("bike", "ped"), (RIDER, WALKER)
        bodies = (body(100, 0, 5), body(80, 1, 0))
        normal = EAST
        if order:
            ids, specs, bodies, normal = ids[::-1], specs[::-1], bodies[::-1], (-1.0, 0.0)
        _, record = resolve(ids, specs, bodies, (0.5, 0.0), normal)  # type: ignore[arg-type]
        assert (record.vru, record.kind, record.vehicle) == ("ped", "pedestrian", "bike")
        assert record.vehicle_speed == 5.0
        assert record.launch_speed == pytest.approx(500 / 180)


@pytest.mark.parametrize(
    ("v_first", "v_second", "struck"), [(4.0, 6.0, "a"), (6.0, 4.0, "b"), (5.0, 5.0, "a")]
)
def test_of_two_cyclists_the_record_is_about_the_slower_the_first_on_a_tie(
    v_first: float, v_second: float, struck: str
) -> None:
    """Two 100 kg cyclists, a behind b, both going east: the slower one is the struck one.

    When a is the faster (6 into 4 m/s) they close; otherwise they do not, no impact is
    resolved and the struck one's launch speed is its own speed. At equal speeds, the first.
    """
    impact, record = resolve(
        ("a", "b"), (RIDER, RIDER), (body(100, 0, v_first), body(100, 1, v_second)), (0.5, 0), EAST
    )
    other = "b" if struck == "a" else "a"
    assert (record.vru, record.kind, record.vehicle) == (struck, "cyclist", other)
    assert record.vehicle_speed == (v_second if struck == "a" else v_first)
    if v_first > v_second:
        assert impact is not None
        assert record.launch_speed == pytest.approx(5.0)  # (600 + 400) / 200
    else:
        assert impact is None
        assert record.launch_speed == min(v_first, v_second)


def test_a_pair_not_closing_has_no_impact_and_the_road_user_keeps_its_speed() -> None:
    """A pedestrian walking away from a car at rest: no impact, launch speed 1.5 m/s."""
    impact, record = resolve(
        ("car", "ped"), (CAR, WALKER), (body(2000, 0, 0), body(80, 2, 1.5)), (1.0, 0.0), EAST
    )
    assert impact is None
    assert record == VruImpact("ped", "pedestrian", "car", 0.0, 1.5)


def test_the_record_as_json_whole() -> None:
    """``to_dict`` at μ = 0.7 of a pedestrian launched at 10 m/s by a car at 12 m/s."""
    record = VruImpact("ped", "pedestrian", "car", 12.0, 10.0)
    flat = 100.0 / (2 * 0.7 * GRAVITY)
    assert record.to_dict(0.7) == {
        "ID": "ped",
        "kind": "pedestrian",
        "vehicle": "car",
        "vehicle_speed": 12.0,
        "launch_speed": 10.0,
        "model": "point_mass",
        "throw": {
            "speed": 10.0,
            "friction": 0.7,
            "distance_flat": pytest.approx(flat),
            "distance_max": pytest.approx(flat * 1.49),
        },
    }
    assert GRAVITY == 9.81
    assert pytest.approx(7.281, abs=5e-4) == 100.0 / (2 * 0.7 * 9.81)  # the docstring's
