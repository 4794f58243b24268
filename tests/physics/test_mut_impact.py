"""The impact's boundaries and whole outputs, worked by hand (issue 18, mutation survivors).

Every geometry here uses powers of two (masses 1024 kg, lever arms of 1 or 2 m, yaw inertias
1024 or 4096 kg m²), so the compliance entries K (docs/background/impact.md: du = −K P in the
(n, t) frame, K_nn = Σ 1/m + Σ (r × n)² / I, K_nt = Σ (r × n)(r · n) / I, K_tt = Σ 1/m +
Σ (r · n)² / I) are exact binary fractions and each boundary is hit exactly, not within
rounding. The sticking impulse is K⁻¹ (u_n, u_t); the sliding one P_n (n + s μ t) with
P_n = u_n / (K_nn + s μ K_nt), s the sign of the sticking impulse's tangential part.
"""

from __future__ import annotations

import json
import math

import pytest

from atomic_models.physics.impact import (
    ImpactError,
    ImpactMode,
    RigidBody,
    clock_hour,
    closing_speed,
    planar_impact,
)

N = (1.0, 0.0)  # the normal: body 1 → body 2 along +x; the tangent t is then (0, 1)


def _tie(ut: float) -> tuple[RigidBody, RigidBody]:
    """Body 1 (centre 2 m behind the point) at (2, ut) m/s into body 2 (2 m ahead), at rest.

    Lever arms along n only: r × n = 0, so K_nt = 0, K_nn = 2/1024 and K_tt = 2/1024 +
    2·4/4096 = 4/1024. Sticking: P_n = u_n / K_nn = 1024 N s, P_t = u_t / K_tt = 256 u_t.
    """
    b1 = RigidBody(1024, 4096, (-2.0, 0.0), (2.0, ut), 90.0)
    b2 = RigidBody(1024, 4096, (2.0, 0.0), (0.0, 0.0), 90.0)
    return b1, b2


def test_sticking_exactly_at_the_friction_limit_is_a_full_impact() -> None:
    """|P_t| = μ P_n exactly (512 = 0.5 · 1024) is still FULL; a hair more tangential is SLIDING.

    At the limit the sticking impulse (1024, 512) N s is used: body 2 gains (1, 0.5) m/s and
    each body 512 N s × 2 m / 4096 kg m² = 0.25 rad/s of yaw.
    """
    r = planar_impact(*_tie(2.0), (0.0, 0.0), N, restitution=0.0, friction=0.5)
    assert r.mode is ImpactMode.FULL
    assert (r.critical_ratio, r.impulse_normal, r.impulse_tangential) == (0.5, 1024.0, 512.0)
    assert r.delta_v2 == (1.0, 0.5)
    assert (r.delta_yaw_rate1, r.delta_yaw_rate2) == (0.25, 0.25)
    beyond = planar_impact(
        *_tie(math.nextafter(2.0, 3.0)), (0.0, 0.0), N, restitution=0.0, friction=0.5
    )
    assert beyond.mode is ImpactMode.SLIDING
    assert beyond.critical_ratio > 0.5


def test_the_default_friction_is_one_half() -> None:
    """The documented default μ = 0.5: the tie above, without a ``friction`` argument.

    It is FULL at the limit, and SLIDING a hair more tangential.
    """
    assert planar_impact(*_tie(2.0), (0.0, 0.0), N, restitution=0.0).mode is ImpactMode.FULL
    beyond = planar_impact(*_tie(math.nextafter(2.0, 3.0)), (0.0, 0.0), N, restitution=0.0)
    assert beyond.mode is ImpactMode.SLIDING


def test_a_gentle_bump_sticks_however_small_its_impulse() -> None:
    """1000 kg at 1 mm/s into 1000 kg at rest, collinear, e = 0: a 0.5 N s FULL impact.

    Known answer (the docstring's collinear plastic case scaled down): both leave at 0.5 mm/s,
    no tangential impulse, μ0 = 0. A sticking test that needed more than 1 N s would call
    this SLIDING and push the cars sideways.
    """
    b1 = RigidBody(1000, 1500, (-2.0, 0.0), (0.001, 0.0), 90.0)
    b2 = RigidBody(1000, 1500, (2.0, 0.0), (0.0, 0.0), 90.0)
    r = planar_impact(b1, b2, (0.0, 0.0), N, restitution=0.0, friction=0.5)
    assert r.mode is ImpactMode.FULL
    assert r.critical_ratio == 0.0
    assert r.impulse_normal == pytest.approx(0.5, rel=1e-12)
    assert r.impulse_tangential == 0.0
    assert r.body1_after.velocity == pytest.approx((0.0005, 0.0), abs=1e-15)
    assert r.body2_after.velocity == pytest.approx((0.0005, 0.0), abs=1e-15)


# Sticking would need exactly no normal impulse: body 1's centre is 2 m behind and 1 m to the
# right of the point (r = (2, 1): r × n = −1, r · n = 2), body 2's centre is at the point,
# both 1024 kg and 1024 kg m². K_nn = 3/1024, K_nt = −2/1024, K_tt = 6/1024, and the
# approach (u_n, u_t) = (1, −3) m/s gives K_tt u_n − K_nt u_t = (6 − 6)/1024 = 0.
ZERO_STICK = (
    RigidBody(1024, 1024, (-2.0, -1.0), (1.0, -3.0), 0.0),
    RigidBody(1024, 1024, (0.0, 0.0), (0.0, 0.0), 0.0),
)


def test_a_sticking_impulse_of_exactly_zero_normal_part_slides() -> None:
    """At the boundary P_n = 0 the impact slides, with μ0 = −inf (the sign of P_t < 0).

    Sliding with s = −1, μ = 0.5: P_n = 1 / (3/1024 + 0.5 · 2/1024) = 256 N s, P_t = −128.
    """
    r = planar_impact(*ZERO_STICK, (0.0, 0.0), N, restitution=0.0, friction=0.5)
    assert r.mode is ImpactMode.SLIDING
    assert r.critical_ratio == -math.inf
    assert (r.impulse_normal, r.impulse_tangential) == (256.0, -128.0)


def test_the_whole_result_as_json_by_hand() -> None:
    """``to_dict`` of the zero-sticking impact, every value worked by hand.

    Impulse on body 2 P = (256, −128) N s: Δv2 = P / 1024 = (0.25, −0.125) m/s, Δv1 = −Δv2,
    so body 1 leaves at (0.75, −2.875). Body 1's yaw: −r × P / I (clockwise positive) with
    r × (−P) = 2·128 − 1·(−256) = 512, i.e. −0.5 rad/s. Energies: ½·1024·10 = 5120 J before,
    512·8.828125 + 128 + 512·0.078125 = 4688 J after, 432 J lost. |Δv| = √0.078125 =
    0.279508 m/s each, so the energy splits evenly: EES = √(432 / 1024) = 0.649519 m/s.
    Δv2 points 116.565° (atan2(0.25, −0.125)), Δv1 296.565°; the force on body 1 comes from
    116.565° (4 o'clock for a car heading north), on body 2 from 296.565° (10 o'clock). μ0 =
    −inf is not JSON: None. Floats are rounded to 6 significant digits.
    """
    r = planar_impact(*ZERO_STICK, (0.0, 0.0), N, restitution=0.0, friction=0.5)
    body = {"mass": 1024.0, "yaw_inertia": 1024.0, "heading": 0.0}
    want = {
        "body1_after": {
            **body,
            "position": [-2.0, -1.0],
            "velocity": [0.75, -2.875],
            "yaw_rate": -0.5,
        },
        "body2_after": {
            **body,
            "position": [0.0, 0.0],
            "velocity": [0.25, -0.125],
            "yaw_rate": 0.0,
        },
        "point": [0.0, 0.0],
        "normal": [1.0, 0.0],
        "mode": "sliding",
        "critical_ratio": None,
        "impulse": [256.0, -128.0],
        "impulse_normal": 256.0,
        "impulse_tangential": -128.0,
        "delta_v1": [-0.25, 0.125],
        "delta_v2": [0.25, -0.125],
        "delta_v1_magnitude": 0.279508,
        "delta_v2_magnitude": 0.279508,
        "delta_v1_direction": 296.565,
        "delta_v2_direction": 116.565,
        "delta_yaw_rate1": -0.5,
        "delta_yaw_rate2": 0.0,
        "energy_before": 5120.0,
        "energy_after": 4688.0,
        "energy_lost": 432.0,
        "pdof1_deg": 116.565,
        "pdof2_deg": 296.565,
        "clock1": 4,
        "clock2": 10,
        "ees1": 0.649519,
        "ees2": 0.649519,
    }
    got = r.to_dict()
    assert got == want
    assert isinstance(got["clock1"], int) and isinstance(got["mode"], str)
    json.dumps(got, allow_nan=False)


A = RigidBody(1000, 1500, (0, 0), (10, 0), 90)
B = RigidBody(1000, 1500, (4, 0), (0, 0), 90)


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (
            lambda: closing_speed(A, B, (math.nan, 0.0), N),
            "closing_speed 'point' must be a pair of finite numbers (got (nan, 0.0))",
        ),
        (
            lambda: closing_speed(A, B, (2.0, 0.0), (1.0,)),
            "closing_speed 'normal' must be a pair of finite numbers (got (1.0,))",
        ),
        (
            lambda: closing_speed(A, B, (2.0, 0.0), (0.0, 0.0)),
            "closing_speed 'normal' must be a non-zero vector (got (0.0, 0.0))",
        ),
        (
            lambda: planar_impact(A, B, (2.0, math.inf), N),
            "planar_impact 'point' must be a pair of finite numbers (got (2.0, inf))",
        ),
        (
            lambda: planar_impact(A, B, (2.0, 0.0), (1e-13, 0.0)),
            "planar_impact 'normal' must be a non-zero vector (got (1e-13, 0.0))",
        ),
        (
            lambda: planar_impact(A, B, (2.0, 0.0), N, restitution=1.5),
            "planar_impact 'restitution' must be in [0, 1] (got 1.5)",
        ),
        (
            lambda: planar_impact(A, B, (2.0, 0.0), N, friction=math.inf),
            "planar_impact 'friction' must be finite and >= 0 (got inf)",
        ),
        (
            lambda: planar_impact(A, B, (2.0, 0.0), N, model="kudlich"),
            "planar_impact 'model' must be one of 'poisson', 'newton' (got 'kudlich')",
        ),
        (
            lambda: planar_impact(A, B, (2.0, 0.0), (0.0, 1.0)),
            "planar_impact: bodies are not approaching at the impact point "
            "(closing speed along the normal must be > 0, got 0.0 m/s)",
        ),
        (
            lambda: planar_impact(A, B, (2.0, 0.0), (-1.0, 0.0)),
            "planar_impact: bodies are not approaching at the impact point "
            "(closing speed along the normal must be > 0, got -10.0 m/s)",
        ),
    ],
)
def test_errors_name_the_function_the_argument_and_the_value(call, message) -> None:
    """Whole messages: who (the public function called), which argument, the rule, the value."""
    with pytest.raises(ImpactError) as info:
        call()
    assert str(info.value) == message


def test_closing_speed_known_answer() -> None:
    """A at 10 m/s east into B at rest: 10 m/s along +x, 6 m/s along (0.6, 0.8), −10 reversed."""
    assert closing_speed(A, B, (2.0, 0.0), N) == 10.0
    assert closing_speed(A, B, (2.0, 0.0), (3.0, 4.0)) == pytest.approx(6.0, abs=1e-12)
    assert closing_speed(A, B, (2.0, 0.0), (-2.0, 0.0)) == -10.0


def test_an_elastic_frictionless_newton_impact_is_resolved_within_rounding() -> None:
    """Newton with e = 1, μ = 0 conserves energy, so the impact is resolved, not refused.

    Energy before: ½·1500·65 + ½·2500·0.2² + ½·1200·5 = 51 800 J. The normal relative
    velocity at the point reverses (Newton's law with e = 1). Rounding leaves a gain of about
    1e-11 J here, far inside the documented allowance of 1e-9 of the energy before (5e-5 J).
    """
    b1 = RigidBody(1500, 2500, (0.0, 0.0), (8.0, 1.0), 90.0, 0.2)
    b2 = RigidBody(1200, 2000, (4.0, 0.5), (-2.0, 1.0), 0.0)
    before = closing_speed(b1, b2, (2.0, 0.25), N)
    r = planar_impact(b1, b2, (2.0, 0.25), N, restitution=1.0, friction=0.0, model="newton")
    assert r.energy_before == 51800.0
    assert r.energy_after == pytest.approx(51800.0, rel=1e-12)
    after = closing_speed(r.body1_after, r.body2_after, (2.0, 0.25), N)
    assert after == pytest.approx(-before, rel=1e-12)


def test_a_normal_of_any_length_is_normalised_in_both_components() -> None:
    """A at (10, 5) m/s into B at rest along (3, 4): u·n̂ = (10·3 + 5·4) / 5 = 10 m/s."""
    a = RigidBody(1000, 1500, (0, 0), (10, 5), 90)
    assert closing_speed(a, B, (2.0, 0.0), (3.0, 4.0)) == pytest.approx(10.0, abs=1e-12)
    assert closing_speed(a, B, (2.0, 0.0), (0.3, 0.4)) == pytest.approx(10.0, abs=1e-12)


@pytest.mark.parametrize("pdof", [0.0, 14.0, 15.0, 16.0, 44.0, 45.0, 180.0, 344.0, 345.0, 359.0])
@pytest.mark.parametrize("turns", [-2, -1, 1, 2])
def test_a_pdof_whole_turns_away_is_on_the_same_hour(pdof: float, turns: int) -> None:
    """Law: a PDOF is an angle, so adding whole turns changes no clock hour.

    Known answers at the sector edges (half-up, the docstring): 375° is 15° (1 o'clock),
    -16° is 344° (11 o'clock), -15° is 345° (12 o'clock); every value here is exact.
    """
    assert clock_hour(pdof + 360.0 * turns) == clock_hour(pdof)
    assert (clock_hour(375.0), clock_hour(-16.0), clock_hour(-15.0)) == (1, 11, 12)
