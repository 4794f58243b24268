"""A planar run-out that cannot come to rest within the horizon fails with its whole message.

Known answer: locked wheels on a road of friction μ decelerate a sliding car at about μ g;
with g = 1e-3 m/s² (a valid, positive gravity) a car at 10 m/s would need about
10 / (0.8 · 1e-3) ≈ 12 500 s to stop, far past ``HORIZON`` = 900 s.
"""

from __future__ import annotations

import pytest

from atomic_models.physics.planar import PlanarRunOut
from atomic_models.physics.planar_track import HORIZON
from atomic_models.physics.rigid_body import RigidBody
from atomic_models.physics.runout import RunOutError


@pytest.mark.parametrize("integrator", ["dopri", "solve_ivp"])
def test_no_rest_within_the_horizon_is_an_error_naming_the_horizon(integrator: str) -> None:
    """Both integrators: ``RunOutError`` with the message compared whole."""
    assert HORIZON == 900.0
    body = RigidBody(1200.0, 1800.0, (0.0, 0.0), (10.0, 0.0), 90.0, 0.0)
    with pytest.raises(RunOutError) as err:
        PlanarRunOut(body, gravity=1e-3, integrator=integrator)
    assert str(err.value) == "PlanarRunOut: no rest within 900 s of the impact"
