"""The pair's speed bound counts the accelerations: a car pulling away from rest into a parked one.

``relative_speed_bound`` bounds how fast two footprints close in [t0, t1] by the relative
centre speed at t0 *plus both accelerations times the window* (never more than the sum of
the speeds), plus the spins. Known answer, by hand: a GV80 (4.945 m long) standing on a
straight northbound lane pulls away at 2 m/s² towards a Kia Morning (3.595 m) parked with
10 m between the bumpers. Both are at rest at t0 = 0, so the relative speed there is 0; over
[0, 1] the GV80 reaches 2 m/s, and the bound is min(0 + 2 · 1, 2 + 0) = 2 m/s. Its front
bumper covers s = t² (a / 2 = 1 m/s²), so they touch at t* = √10 s.
"""

from __future__ import annotations

import math

from atomic_models import get_vehicle
from atomic_models.detector import CollisionDetector, relative_speed_bound
from atomic_models.physics.motion import PathLeg
from maps import Path

GV80, MORNING = get_vehicle("genesis_gv80"), get_vehicle("kia_morning")
SPECS = {"gv80": GV80, "morning": MORNING}
LANE = Path([(0.0, 0.0), (0.0, 200.0)])
GAP = 10.0  # m between the GV80's front bumper and the Morning's rear one


def legs() -> tuple[PathLeg, PathLeg]:
    gv = PathLeg("gv80", 0.0, LANE, 0.0, 0.0, 2.0, 30.0)
    s_parked = GV80.length_m / 2 + GAP + MORNING.length_m / 2
    return gv, PathLeg("morning", 0.0, LANE, s_parked, 0.0)


class Track:
    """A leg with its footprint, as the detector pairs them (``contact_bounds._Track``)."""

    def __init__(self, leg: PathLeg, spec) -> None:
        self.leg, self.pose_at = leg, leg.pose_at
        self.length, self.width = spec.length_m, spec.width_m
        self.half_diagonal = math.hypot(self.length, self.width) / 2


def test_the_bound_from_rest_is_the_acceleration_times_the_window() -> None:
    """min(|Δv(0)| + (2 + 0) · 1, 2 + 0) + no spin = 2 m/s over [0, 1]; 4 m/s over [0, 2]."""
    gv, parked = legs()
    a, b = Track(gv, GV80), Track(parked, MORNING)
    assert relative_speed_bound(a, b, 0.0, 1.0) == 2.0
    assert relative_speed_bound(a, b, 0.0, 2.0) == 4.0


def test_a_car_pulling_away_from_rest_hits_a_car_parked_across_its_lane_at_sqrt_10_s() -> None:
    """The detector's first contact is in [t* − tol, t*], t* = √10 s (not missed, not late).

    The Morning stands across the lane (heading east, its near side 10 m ahead of the GV80's
    bumper), so the pair is not on one line and the search steps by ``relative_speed_bound``.
    Its own minimum step still finds this contact within tol without the acceleration term
    (checked by hand: 3.16197 s instead of 3.16205 s), so the test above pins the term.
    """
    gv, _ = legs()
    y = GV80.length_m / 2 + GAP + MORNING.width_m / 2
    across = PathLeg("morning", 0.0, Path([(-100.0, y), (100.0, y)]), 100.0, 0.0)
    det = CollisionDetector("detector", SPECS, tol=1e-3, horizon=20.0)
    s = det.delta_ext(det.initial_state(), 0.0, {"motion": (gv, across)})
    t, pair = s.next
    assert pair == ("gv80", "morning")
    t_star = math.sqrt(GAP)
    assert t_star - 1e-3 - 1e-9 <= t <= t_star + 1e-9
    t_pred, contact = s.predictions[pair]
    assert t_pred == t and contact.t <= contact.t_touch <= contact.t + 1e-3
