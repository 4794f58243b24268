"""The planar run-out's trajectory: continuous where the integration hands over to the slide.

Laws, not numbers: a body's pose is continuous in time, also at the rest event where the
integrated motion ends and the closed-form slide (``RunOut``) takes over; and a body that
starts below the rest thresholds moves no faster than it started, in any direction.
"""

from __future__ import annotations

import math

import pytest

from atomic_models.physics.planar import PlanarRunOut
from atomic_models.physics.rigid_body import RigidBody


@pytest.mark.parametrize("integrator", ["dopri", "solve_ivp"])
def test_the_pose_is_continuous_at_the_hand_over_to_the_slide(integrator: str) -> None:
    """Law: just before and at the rest event the pose agrees to a micrometre (and 1e-6°)."""
    body = RigidBody(1200.0, 1800.0, (1.0, 2.0), (8.0, 3.0), 45.0, 0.5)
    run = PlanarRunOut(body, integrator=integrator)
    traj = run._run
    te = traj.t_event
    assert 0.0 < te < traj.t_stop
    before, at = traj.pose(math.nextafter(te, 0.0)), traj.pose(te)
    assert math.dist(before[:2], at[:2]) < 1e-6
    assert abs((before[2] - at[2] + 180.0) % 360.0 - 180.0) < 1e-6
    mid = 0.5 * (te + traj.t_stop)
    assert math.dist(traj.pose(mid)[:2], at[:2]) <= math.dist(traj.tail.rest[:2], at[:2]) + 1e-9


@pytest.mark.parametrize("velocity", [(0.01, 0.0), (0.0, 0.01), (-0.006, 0.008)])
def test_a_creeping_start_is_bounded_by_its_own_speed_in_any_direction(
    velocity: tuple[float, float],
) -> None:
    """1 cm/s, below both rest thresholds: the speed bound is that 1 cm/s, whichever way."""
    run = PlanarRunOut(RigidBody(1200.0, 1800.0, (1.0, 2.0), velocity, 45.0, 0.0))
    assert run.steps == 1
    assert run.speed_bound(0.0, 1.0) == pytest.approx(0.01, rel=1e-9)
