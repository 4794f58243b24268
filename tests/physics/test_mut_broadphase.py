"""SweptCircles on a leg that is not on a path: the radius from the leg's speed bound, by hand.

The class docstring: on any leg but a ``PathLeg`` the distance travelled in a slot is taken
as the speed bound times the slot length Δ, and the circle's radius is half of it plus the
reach plus ``MARGIN``. A car sliding straight from 10 m/s (no spin) has, for the slot
[jΔ, (j+1)Δ], the speed bound of its run-out there: its speed at the slot's start.
"""

from __future__ import annotations

import pytest

from atomic_models.physics.broadphase import MARGIN, SweptCircles
from atomic_models.physics.motion import FreeLeg
from atomic_models.physics.rigid_body import RigidBody
from atomic_models.physics.runout import RunOut


@pytest.mark.parametrize("slot", [0.5, 2.0])
def test_a_sliding_cars_circles_grow_with_its_speed_bound_times_the_slot(slot: float) -> None:
    """Radius = bound(jΔ, (j+1)Δ) Δ / 2 + reach + MARGIN, centre between the slot's ends."""
    body = RigidBody(1500.0, 2500.0, (0.0, 0.0), (10.0, 0.0), 90.0, 0.0)
    leg = FreeLeg("car", 0.0, RunOut(body))
    circles = SweptCircles({"car": 2.5}, 6.0, slot)
    circles.refresh({"car": leg})
    moving = [j for j in range(3) if j * slot < leg.t_stop]  # it stops after 10 / (0.7 g) s
    assert moving
    for j in moving:
        t, u = j * slot, (j + 1) * slot
        bound = leg.speed_bound(t, u)
        assert bound > 0.0
        assert circles.r[0, j] == pytest.approx(0.5 * bound * slot + 2.5 + MARGIN, rel=1e-12)
        mid_x = 0.5 * (leg.pose_at(t)[0] + leg.pose_at(u)[0])
        assert circles.cx[0, j] == pytest.approx(mid_x, rel=1e-12)
