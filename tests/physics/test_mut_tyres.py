"""An ABS wheel braking while it slips sideways: Dugoff's combined slip, worked by hand.

Dugoff, Fancher & Segel, SAE 700377 (1970), as ``tyres.dugoff`` cites it: demands
F0x = C_kappa s / (1 - kappa), F0y = C_alpha tan(alpha) / (1 - kappa), lambda = mu N / (2 |F0|),
force -F0 f(lambda) with f = lambda (2 - lambda) below 1. The wheel's slip and slip angle are
taken against the regularised rolling speed v = sqrt(u_long² + 0.5²) (``wheel_force``).
"""

from __future__ import annotations

import math

import pytest

from atomic_models.physics.tyres import BrakeState, TyreParameters, wheel_force


def test_abs_wheel_with_a_slip_angle_by_hand() -> None:
    """A wheel rolling east at 20 m/s with its patch drifting 1 m/s to its right (south).

    Wheel frame: e = (1, 0), its right n = (0, -1); u_long = 20, u_lat = 1 m/s, so
    v = sqrt(400.25), s = kappa 20 / v, tan(alpha) = 1 / v. The force is Dugoff's -F0 f in
    (e, n), pointing backwards and to the wheel's left (north): (-f F0x, +f F0y) in the world.
    """
    tyres = TyreParameters()
    load = 4000.0
    kappa, mu = tyres.abs_slip, tyres.road_friction
    c_long, c_lat = tyres.longitudinal_stiffness * load, tyres.cornering_stiffness * load
    v = math.sqrt(400.25)
    f0x = c_long * (kappa * 20.0 / v) / (1.0 - kappa)
    f0y = c_lat * (1.0 / v) / (1.0 - kappa)
    lam = mu * load / (2.0 * math.hypot(f0x, f0y))
    assert lam < 1.0  # the saturating branch
    f = lam * (2.0 - lam)
    fx, fy = wheel_force(BrakeState.ABS, 20.0, -1.0, 1.0, 0.0, load, tyres)
    assert fx == pytest.approx(-f * f0x, rel=1e-12)
    assert fy == pytest.approx(f * f0y, rel=1e-12)
    assert math.hypot(fx, fy) < mu * load
