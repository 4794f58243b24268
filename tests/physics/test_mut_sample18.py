"""Behaviours the physics mutation sample (seed 18, draws 51-200) found unpinned, each by hand.

Issue 18's physics sample ran these draws after round 4's tests (docs/quality.md, "Physics
modules, round 5"); each test here pins the whole behaviour one of its survivors changed,
with the answer worked out in its docstring: the broad phase's slot length, a pose jump at
the very end of a contact search, a gap held exactly on a threshold, the integrator's
starting step for a system at rest, a run-out's refusal of a non-body, the state of a
sliding car on a leg track, and the point-mass impact's EES and yaw. The second part is for
draws 201-350: the secant step on a linear event, the paper's 1 m rule, legs' JSON,
rectangles that only touch, a run-out's bounds at rest and on its closing slide, the
kinetic energy, and the road user's PDOF.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import attrs
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from atomic_models.physics import PathLeg
from atomic_models.physics.along import on_one_line
from atomic_models.physics.broadphase import SweptCircles, slot_length
from atomic_models.physics.contact import Feature, first_contact
from atomic_models.physics.crossing import _h_at, crossing_time
from atomic_models.physics.dopri import _root, integrate
from atomic_models.physics.geometry import paper_check_collision
from atomic_models.physics.impact import ImpactError
from atomic_models.physics.motion import Departure, FreeLeg, StaticLeg
from atomic_models.physics.penetration import after_contact, overlap, signed_distance
from atomic_models.physics.planar import ACCEL_MARGIN, PlanarRunOut
from atomic_models.physics.planar_track import SPEED_MARGIN, Trajectory, kinetic_energy
from atomic_models.physics.rigid_body import RigidBody
from atomic_models.physics.runout import RunOut, RunOutError
from atomic_models.physics.tracks import LegTrack
from atomic_models.physics.tyres import BrakeState
from atomic_models.physics.vru_impact import point_mass_impact
from coupled_models import DEMO_SCENARIO, load_scenario
from devs_crash import INFINITY

ROUTE = load_scenario(DEMO_SCENARIO).grid().route("west_east")
G = 9.80665


def test_the_slot_is_half_a_window_or_a_500th_of_the_horizon() -> None:
    """The docstring's ``max(window / 2, horizon / 500)``, each side winning once."""
    assert slot_length(10.0, 1.0) == 0.5  # half the window
    assert slot_length(1000.0, 0.5) == 2.0  # 500 slots over the horizon
    assert slot_length(250.0, 1.0) == 0.5  # the tie: both 0.5


@attrs.frozen
class Corner:
    """A 4 m x 2 m box at rest at x = 0 that turns a corner onto x = 10 m at ``t_jump``.

    The pose jumps (a radius-0 corner); the speed bound is 0 on each side of the jump.
    """

    t_jump: float
    bound: float = 0.0  # a true bound on each side of the jump, however loose
    length: float = 4.0
    width: float = 2.0

    def pose_at(self, t: float) -> tuple[float, float, float]:
        return (10.0 if t >= self.t_jump else 0.0, 0.0, 90.0)

    def speed_bound(self, t0: float, t1: float) -> float:
        return self.bound


@attrs.frozen
class Box:
    """A rectangle sliding at a constant velocity without turning (pose = p0 + v t).

    ``bound`` is its speed bound, by default its true speed; a larger one is still true.
    """

    length: float
    width: float
    x0: float
    y0: float
    heading: float
    vx: float = 0.0
    bound: float | None = None

    def pose_at(self, t: float) -> tuple[float, float, float]:
        return (self.x0 + self.vx * t, self.y0, self.heading)

    def speed_bound(self, t0: float, t1: float) -> float:
        return abs(self.vx) if self.bound is None else self.bound


PARKED = Box(4.0, 2.0, 10.0, 0.0, 90.0)
"""A 4 m x 2 m box at rest at (10, 0), where ``Corner`` jumps to."""


@pytest.mark.parametrize("t1", [1.0, 1.5])
def test_a_jump_at_the_last_instant_searched_is_a_contact_there(t1: float) -> None:
    """The pose jumps onto the parked box at t = 1: the contact is at 1.0, also when t1 = 1.

    Between jumps the speed bound is 0, so the search clears each piece at once; the jump's
    own instant is tested just after it (``first_contact``'s docstring: jumps in (t0, t1]),
    which is what finds this contact, even when the jump is the search's last instant.
    """
    found = first_contact(Corner(1.0), PARKED, 0.0, t1, jumps=[1.0])
    assert found is not None
    assert found.t == 1.0 and found.t_touch == 1.0
    assert first_contact(Corner(1.0), PARKED, 0.0, math.nextafter(1.0, 0.0), jumps=[1.0]) is None


def test_a_jump_into_contact_is_reported_at_the_jump_with_a_loose_bound_before_it() -> None:
    """A jump into contact is reported at the jump even when the piece before it is searched.

    With a (true but loose) 20 km/s bound the piece before the jump is searched window by
    window up to the float just before 1 s; the overlap the jump makes is still reported at
    1.0, its first instant, not inside the last window before it.
    """
    found = first_contact(Corner(1.0, bound=20000.0), PARKED, 0.0, 1.5, jumps=[1.0])
    assert found is not None
    assert (found.t, found.t_touch) == (1.0, 1.0)


def _leg(s0: float, v0: float, a: float, v_limit: float) -> PathLeg:
    return PathLeg("car", 0.0, ROUTE, s0, v0, a, v_limit)


def test_a_gap_held_exactly_on_the_threshold_then_opening_is_no_crossing() -> None:
    """The gap held exactly on a 10 m threshold for 5 s, then opening: h never goes below 0.

    Both accelerate at 1 m/s² from 10 m/s; the follower's limit is 15 m/s (reached at 5 s),
    the leader's 20 m/s (at 10 s). The gap stays 14 - 4 = 10 m until 5 s, so h = gap - 10
    is identically 0 on the first piece (not inside: inside is h < 0), then grows. A root
    where h only touches zero is no crossing (``crossing_time``'s docstring).
    """
    follower, leader = _leg(0.0, 10.0, 1.0, 15.0), _leg(14.0, 10.0, 1.0, 20.0)
    assert crossing_time(follower, leader, 4.0, (1.0, 10.0, 0.0), 0.0) == INFINITY


def test_a_system_at_rest_starts_with_scipys_micro_step() -> None:
    """dy/dt = 0: the starting step is max(1e-6, h0 1e-3) = 1e-6 s, as in scipy's RK45.

    Hairer, Nørsett & Wanner II.4 (scipy's ``select_initial_step``): d1 = d2 = 0, so h1 =
    max(1e-6, h0 10⁻³) with h0 = 1e-6, and the first step is min(100 h0, h1) = 1e-6; then
    the error is 0 and every step grows tenfold. scipy is the oracle for every node.
    """

    def rest(t: float, y: Sequence[float]) -> list[float]:
        return [0.0, 0.0]

    sol, t_event, y_end = integrate(rest, [1.0, -2.0], 1.0, 1e-6, 1e-9, lambda y: 1.0)
    ref = solve_ivp(rest, (0.0, 1.0), [1.0, -2.0], method="RK45", rtol=1e-6, atol=1e-9)
    assert t_event is None and y_end == (1.0, -2.0)
    assert sol.ts[1] == pytest.approx(1e-6, rel=1e-12)
    np.testing.assert_allclose(sol.ts, ref.t, rtol=1e-12)


def test_a_planar_run_out_refuses_a_start_that_is_not_a_body() -> None:
    """The whole message: which field, the rule, what it got."""
    with pytest.raises(RunOutError) as err:
        PlanarRunOut(start=(0.0, 0.0))  # type: ignore[arg-type]
    assert str(err.value) == "PlanarRunOut.start: must be a RigidBody (got tuple)"


def _sliding(velocity: tuple[float, float]) -> LegTrack:
    """A 1000 kg car heading east (90°) sliding from the origin at t = 2 s, not turning."""
    body = RigidBody(1000.0, 1500.0, (0.0, 0.0), velocity, 90.0, 0.0)
    return LegTrack([(2.0, FreeLeg("car", 2.0, RunOut(body, road_friction=0.7, gravity=G)))])


def test_a_sliding_cars_state_is_its_speed_along_its_heading() -> None:
    """Heading east, sliding at (3, 4) m/s: speed along the heading 3/5 of |v| = 5 - 0.7 g τ.

    The closed-form run-out decelerates at μ g against the velocity without turning it
    (``RunOut``'s docstring); ``safety.snapshot`` takes the speed along the heading,
    v·(sin h, cos h) for h clockwise from north. At τ = 0.5 s: |v| = 5 - 3.4323275 =
    1.5676725 m/s, 0.6 of it east: 0.9406035 m/s (below 1 m/s on purpose); the centre has
    moved (5 τ - μ g τ²/2) = 1.6419181 m along (0.6, 0.8). ``states`` agrees.
    """
    track = _sliding((3.0, 4.0))
    x, y, h, v = track.state_at(2.5)
    d = 5.0 * 0.5 - 0.5 * 0.7 * G * 0.25
    assert (x, y, h) == pytest.approx((0.6 * d, 0.8 * d, 90.0), abs=1e-12)
    assert v == pytest.approx(0.6 * (5.0 - 0.7 * G * 0.5), abs=1e-12)
    assert v == pytest.approx(0.9406035, abs=1e-7)
    xs, ys, hs, vs = track.states([2.0, 2.5])
    assert (xs[1], ys[1], hs[1], vs[1]) == pytest.approx((x, y, h, v), abs=1e-12)
    assert track.state_at(2.0)[3] == pytest.approx(3.0, abs=1e-12)


def test_a_car_sliding_backwards_has_speed_zero_along_its_heading() -> None:
    """Heading east, sliding west at 3 m/s: the component along the heading is -3, taken as 0."""
    track = _sliding((-3.0, 0.0))
    assert track.state_at(2.25)[3] == 0.0
    assert track.states([2.0, 2.25])[3].tolist() == [0.0, 0.0]


def test_a_point_mass_impact_gives_each_body_its_delta_v_as_ees_and_no_yaw() -> None:
    """EES_i = ΔV_i in a perfectly plastic point-mass impact; no yaw rate is exchanged.

    The docstring's case, 2000 kg at 10 m/s east into 80 kg at rest, M = 2080 kg: the energy
    lost is ½ (m1 m2 / M) v², split in proportion to the ΔVs (m2 v / M and m1 v / M), so
    EES1² = 2 lost (m2 / M) / m1 = (m2 v / M)², i.e. EES1 = ΔV1 = 0.3846 m/s and EES2 =
    ΔV2 = 9.615 m/s. The car spins at 0.5 rad/s and keeps it.
    """
    car = RigidBody(2000.0, 3000.0, (0.0, 0.0), (10.0, 0.0), 90.0, 0.5)
    person = RigidBody(80.0, 10.0, (1.0, 0.0), (0.0, 0.0), 0.0, 0.0)
    r = point_mass_impact(car, person, (1.0, 0.0))
    assert r.ees1 == pytest.approx(800.0 / 2080.0, rel=1e-12)
    assert r.ees2 == pytest.approx(20000.0 / 2080.0, rel=1e-12)
    assert r.ees1 == pytest.approx(r.delta_v1_magnitude, rel=1e-12)
    assert r.ees2 == pytest.approx(r.delta_v2_magnitude, rel=1e-12)
    assert (r.delta_yaw_rate1, r.delta_yaw_rate2) == (0.0, 0.0)
    assert (r.body1_after.yaw_rate, r.body2_after.yaw_rate) == (0.5, 0.0)
    assert r.delta_v1 == pytest.approx((-800.0 / 2080.0, 0.0), abs=1e-12)
    assert r.delta_v2 == pytest.approx((20000.0 / 2080.0, 0.0), abs=1e-12)


@pytest.mark.parametrize(("s", "t"), [(30.0, 2.0), (37.5, 3.0), (39.375, 3.5)])
def test_a_braking_car_reaches_a_point_before_it_stops(s: float, t: float) -> None:
    """A car braking from 20 m/s at 5 m/s² reaches each point before its stop at the closed form.

    It stops at 4 s after 40 m: s = 20 t - 2.5 t², so 30 m at 2 s, 37.5 m at 3 s, 39.375 m at 3.5 s (past 2/3 of the stop, where a closed form 1.5 times
    too long would fall after the stop and give "never"). ``time_at`` is the smallest float
    with ``s_at >= s``.
    """
    leg = _leg(0.0, 20.0, -5.0, 30.0)
    got = leg.time_at(s)
    assert got == pytest.approx(t, abs=1e-12)
    assert leg.s_at(got) >= s > leg.s_at(math.nextafter(got, 0.0))
    assert leg.time_at(40.5) == INFINITY  # past the stop: never (its end speed is 0)


# ---- draws 201-350 ----


def test_the_event_root_of_a_linear_fall_is_the_secant_point_exactly() -> None:
    """g(t) = 1 - t on [0, 3]: regula falsi's first point is the root, 3 - (-2)(3)/(-3) = 1.

    Bisection would only come within 1e-12 of it (1 is not a dyadic fraction of 3).
    """
    assert _root(lambda t: 1.0 - t, 0.0, 1.0, 3.0, -2.0) == 1.0


def test_the_papers_rule_is_centres_at_most_one_metre_apart() -> None:
    """Table 2 of the paper: a collision when hypot(dx, dy) <= 1 m, anywhere on the map."""
    assert paper_check_collision((10.0, 5.0), (10.6, 5.8))  # exactly 1.0 m (0.6, 0.8)
    assert not paper_check_collision((10.0, 5.0), (10.6, 5.81))
    assert paper_check_collision((-10.0, -5.0), (-10.5, -5.0))
    assert not paper_check_collision((10.0, 0.0), (-10.0, 0.0))


def test_a_static_leg_and_a_departure_in_json_whole() -> None:
    """The schedule's forms of an obstacle and of a road user leaving the map."""
    assert StaticLeg("wall", (3.0, 4.0, 90.0)).to_dict() == {
        "leg": "static",
        "vehicle": "wall",
        "pose": [3.0, 4.0, 90.0],
    }
    assert Departure("car", 7.5).to_dict() == {"leg": "departure", "vehicle": "car", "t0": 7.5}


def test_rectangles_that_only_touch_do_not_overlap() -> None:
    """Two 4 m x 2 m boxes heading north, centres 2 m apart side by side: touching, 0 deep.

    ``overlap``'s docstring: touching is 0 deep, so None; the signed distance is 0 (apart by
    0), and 1/1024 m closer they overlap by exactly that much (powers of two: exact floats).
    """
    dims = (4.0, 2.0)
    assert overlap((0.0, 0.0, 0.0), dims, (2.0, 0.0, 0.0), dims) is None
    assert signed_distance((0.0, 0.0, 0.0), dims, (2.0, 0.0, 0.0), dims) == 0.0
    found = overlap((0.0, 0.0, 0.0), dims, (2.0 - 2.0**-10, 0.0, 0.0), dims)
    assert found is not None and found.depth == 2.0**-10


def _planar(speed: float) -> PlanarRunOut:
    return PlanarRunOut(start=RigidBody(1000.0, 1500.0, (0.0, 0.0), (0.0, speed), 0.0, 0.0))


def test_a_planar_run_outs_acceleration_bound_is_mu_g_with_its_margin_then_0() -> None:
    """The acceleration bound is μ g times 1 + margin while it moves, 0 from its rest on.

    |ΣF| / m <= μ g: each tyre gives at most μ N and the loads sum to m g
    (``accel_bound``'s docstring).
    """
    run = _planar(8.0)
    mu_g = run.road_friction * run.gravity
    assert run.accel_bound(0.0, 1.0) == mu_g * (1.0 + ACCEL_MARGIN)
    assert run.accel_bound(math.nextafter(run.t_stop, 0.0), run.t_stop + 1.0) > 0.0
    assert run.accel_bound(run.t_stop, run.t_stop + 1.0) == 0.0


def test_the_kinetic_energy_of_a_translating_and_turning_body() -> None:
    """½ m |v|² + ½ Iz w²: 1000 kg at (3, 4) m/s turning at 2 rad/s, Iz 1500: 12 500 + 3 000 J."""
    body = RigidBody(1000.0, 1500.0, (0.0, 0.0), (0.0, 0.0), 0.0, 0.0)
    assert kinetic_energy(body, 3.0, 4.0, 2.0) == 15500.0
    assert kinetic_energy(body, 0.0, 0.0, -2.0) == 3000.0


def test_the_closing_slides_bounds_hold_the_slide_and_are_0_at_rest() -> None:
    """After the rest event at 2 s, the slide (closed form, 5 m/s, μ 0.7) bounds its own speed.

    Law: the bound from t on is at least the speed at t (the slide's |v| = 5 - μ g τ, τ = t - 2);
    at and after the stop both bounds are 0 (nothing moves).
    """
    start = RigidBody(1000.0, 1500.0, (0.0, 0.0), (5.0, 0.0), 90.0, 0.25)
    tail = RunOut(start, road_friction=0.7, gravity=G)
    e = kinetic_energy(start, 5.0, 0.0, 0.25)
    track = Trajectory([0.0, 2.0], [2.0 * e, e], None, 2.0, tail)
    for tau in (0.0, 0.25, 0.5, 0.625):  # 2 + tau - 2 == tau exactly
        speed = math.hypot(*tail.velocity_at(tau))
        assert speed > 0.0
        assert track.speed_bound(2.0 + tau, start.mass) >= speed
        assert track.speed_bound(2.0 + tau, start.mass) == tail.speed_bound(tau, math.inf)
    assert track.t_stop == 2.0 + tail.t_stop
    assert track.speed_bound(track.t_stop, start.mass) == 0.0
    assert track.yaw_bound(track.t_stop, start.yaw_inertia) == 0.0
    assert track.yaw_bound(track.t_stop + 3.0, start.yaw_inertia) == 0.0


def test_a_pedestrian_hit_by_a_northbound_car_is_a_frontal_force_on_the_car() -> None:
    """A northbound car hitting a walker takes the force from ahead; the walker from its right.

    The car heads north (0°) at 10 m/s, so the impulse on it points south: its force comes
    from straight ahead, PDOF 0° (SAE J224: 12 o'clock). The walker faces east (90°) and is
    pushed north, by a force from the south, its right side: PDOF 90° (3 o'clock).
    """
    car = RigidBody(1500.0, 2500.0, (0.0, 0.0), (0.0, 10.0), 0.0, 0.0)
    walker = RigidBody(75.0, 5.0, (0.0, 2.0), (0.0, 0.0), 90.0, 0.0)
    r = point_mass_impact(car, walker, (0.0, 1.0))
    assert r.pdof1_deg == pytest.approx(0.0, abs=1e-9) or r.pdof1_deg == pytest.approx(360.0)
    assert r.clock1 == 12
    assert r.pdof2_deg == pytest.approx(90.0, abs=1e-9)
    assert r.clock2 == 3


def test_the_event_time_is_scipys_on_the_same_steps() -> None:
    """A damped pendulum from 1 rad, stopped where the angle falls through 0 (about 1.8 s).

    The event is located on the interpolant of the step in which g changes sign; scipy's
    ``solve_ivp`` (RK45, the same steps and the same order-4 interpolant, see
    ``test_mut_dopri.py``) locates its terminal event on that step's interpolant too, so the
    two times agree to rounding; the state there is scipy's ``y_events``.
    """

    def pendulum(t: float, y: Sequence[float]) -> list[float]:
        return [y[1], -math.sin(y[0]) - 0.3 * y[1]]

    def falls(t: float, y: Sequence[float]) -> float:
        return y[0]

    falls.terminal = True  # type: ignore[attr-defined]
    falls.direction = -1.0  # type: ignore[attr-defined]
    sol, t_event, y_event = integrate(pendulum, [1.0, 0.0], 10.0, 1e-6, 1e-9, lambda y: y[0])
    ref = solve_ivp(
        pendulum, (0.0, 10.0), [1.0, 0.0], method="RK45", rtol=1e-6, atol=1e-9, events=falls
    )
    assert t_event is not None and len(sol.ts) > 4  # several steps before the event
    assert t_event == pytest.approx(float(ref.t_events[0][0]), abs=1e-10)
    np.testing.assert_allclose(y_event, ref.y_events[0][0], atol=1e-9)


# ---- draws 351-500 ----


def test_a_graze_a_tenth_of_tol_long_inside_a_window_is_found() -> None:
    """A 2 m box sliding east at 40 m/s past a parked one, overlapping it by 1 mm sideways.

    They overlap while |x_b| < 2: t in [0.95, 1.05] s, a tenth of tol = 1 s. The search (a
    loose 50 m/s bound) steps to 0.76 s, then searches the window [0.76, 1.26], apart at both
    ends, and its bisection must find the touch inside (``first_contact``'s docstring: only a
    touch shorter than about tol / 16 may be missed).
    """
    east = Box(2.0, 2.0, -40.0, 1.999, 0.0, vx=40.0, bound=50.0)
    found = first_contact(east, Box(2.0, 2.0, 0.0, 0.0, 0.0), 0.0, 10.0, tol=1.0)
    assert found is not None
    assert found.t <= 0.95 <= found.t_touch <= 1.05
    assert found.t_touch - found.t <= 1.0


@pytest.mark.parametrize("side", ["front", "flank"])
def test_a_turned_cars_corner_in_the_other_is_a_vertex_of_the_first(side: str) -> None:
    """a, turned 45°, pokes one corner into b (4 m x 2 m, heading 0): vertex of a, edge of b.

    With k = sqrt(1/2), a corner of a (half length 1, half width w) sits at its centre +
    k (i + w j, i - w j), i, j = ±1. "front": a is 2.5 m wide (w = 1.25); its lowest corner,
    (0.25 k, -2.25 k) from the centre, is 0.01 m into b's front edge (y = 2) at x = 0.
    "flank": a is 1.5 m wide (w = 0.75); its leftmost corner, (-1.75 k, -0.25 k), is 1e-10 m
    (under the 1e-9 m inside allowance) into b's right side (x = 1) at y = 0. In both no
    other corner of a is in b and no corner of b is in a.
    """
    k = math.sqrt(0.5)
    if side == "front":
        width, x, y = 2.5, -0.25 * k, 2.0 - 0.01 + 2.25 * k
    else:
        width, x, y = 1.5, 1.0 - 1e-10 + 1.75 * k, 0.25 * k
    a = Box(2.0, width, x, y, 45.0)
    found = first_contact(a, Box(4.0, 2.0, 0.0, 0.0, 0.0), 0.0, 1.0)
    assert found is not None and found.t == 0.0
    assert (found.feature_a, found.feature_b) == (Feature.VERTEX, Feature.EDGE)


def test_the_broad_phase_covers_the_horizon_and_meets_only_circles_that_meet() -> None:
    """Slots of 0.5 s up to a 10 s horizon: a slot at 9 s exists and holds the parked pair.

    Two boxes parked side by side meet in every slot; one 100 m north of the first, level
    with it in x, meets it in none (the circles are 100 m apart; reach about 2.2 m).
    """
    from atomic_models.physics.motion import StaticLeg

    legs = {
        "a": StaticLeg("a", (0.0, 0.0, 0.0)),
        "b": StaticLeg("b", (1.5, 0.0, 0.0)),
        "c": StaticLeg("c", (0.0, 100.0, 0.0)),
    }
    sweeps = SweptCircles({v: math.hypot(2.0, 1.0) for v in legs}, 10.0, 0.5)
    sweeps.refresh(legs)
    assert sweeps.times[-1] >= 10.0 + 0.5
    (row,) = sweeps.overlaps([sweeps.index["a"]], 9.0)
    assert row.shape[1] >= 2  # the slots holding 9 s and 9.5 s at least
    assert row[sweeps.index["b"]].all()
    assert not row[sweeps.index["c"]].any()


@pytest.mark.parametrize(
    ("vf", "s_leader", "threshold"),
    [
        (10.9, 74.4, 6.2),
        (20.1, 82.6, 1.9),
        (8.8, 83.5, 13.2),
        (18.1, 94.1, 10.4),
        (12.5, 23.1, 13.1),
    ],
)
def test_the_crossing_is_reported_once_h_has_changed_sign(
    vf: float, s_leader: float, threshold: float
) -> None:
    """A follower at vf towards a car at rest: at the reported time h is past the threshold.

    These cases (found by a seeded search) have h a few 1e-15 above 0 at the root's float;
    ``_past``'s docstring: the root is nudged until h has changed sign, so an observer told
    at t sees the threshold crossed.
    """
    f = PathLeg("car", 0.0, ROUTE, 0.0, vf, 0.0, 40.0)
    lead = PathLeg("car", 0.0, ROUTE, s_leader, 0.0, 0.0, 40.0)
    cond = (1.0, threshold, 0.0)
    t = crossing_time(f, lead, 4.0, cond, 0.0)
    assert t == pytest.approx((s_leader - 4.0 - threshold) / vf, rel=1e-12)
    assert _h_at(f, lead, 4.0, cond, t) < 0.0
    # h = w gap - off - T closing, written out here (w = 1, T = 0): the gap is below 'off'
    assert lead.s_at(t) - f.s_at(t) - 4.0 - threshold < 0.0


def test_a_car_with_only_its_front_wheels_locked_slides_straight() -> None:
    """Front wheels locked, rear rolling, sliding straight ahead: by symmetry no yaw at all.

    The two front wheels brake alike, so their forces are mirror images about the axis and
    the car keeps its heading (a front wheel braked like a rear one would make it turn).
    """
    body = RigidBody(1500.0, 2500.0, (0.0, 0.0), (0.0, 15.0), 0.0, 0.0)
    run = PlanarRunOut(start=body, brakes=(BrakeState.LOCKED, BrakeState.FREE))
    for t in (0.5, 1.0, 2.0):
        x, _, h = run.pose_at(t)
        assert abs(x) < 1e-9 and (h < 1e-9 or h > 360.0 - 1e-9)
        assert abs(run.yaw_rate_at(t)) < 1e-9


def test_a_trajectorys_speed_bound_is_the_largest_energy_ahead_with_its_margin() -> None:
    """A trajectory's speed bound is sqrt(2 E / m) with E the largest energy ahead.

    E is the largest node energy from the start node of the step holding t on, the slide's
    own start counted, times the margin (1 + SPEED_MARGIN)² (``Trajectory``'s suffix): 8000 J
    in the first step, 2000 J in the third.
    """
    start = RigidBody(1000.0, 1500.0, (0.0, 0.0), (1.0, 0.0), 90.0, 0.0)
    tail = RunOut(start, road_friction=0.7, gravity=G)
    track = Trajectory([0.0, 1.0, 2.0, 3.0], [5000.0, 8000.0, 2000.0, 500.0], None, 3.0, tail)
    m2 = (1.0 + SPEED_MARGIN) ** 2
    assert track.speed_bound(0.5, 1000.0) == pytest.approx(math.sqrt(2 * 8000.0 * m2 / 1000.0))
    assert track.speed_bound(2.5, 1000.0) == pytest.approx(math.sqrt(2 * 2000.0 * m2 / 1000.0))


def test_a_slow_slide_still_decelerates_at_mu_g() -> None:
    """0.8 m/s sliding: the closed form decelerates at μ g until it stops at 0.8 / (μ g) s."""
    body = RigidBody(1000.0, 1500.0, (0.0, 0.0), (0.8, 0.0), 90.0, 0.0)
    run = RunOut(body, road_friction=0.7, gravity=G)
    assert run.accel_bound(0.0, 0.1) == 0.7 * G
    assert run.accel_bound(run.t_translation, 1.0) == 0.0


# ---- draws 501-650 ----


def test_two_legs_on_one_straight_path_are_on_one_line_and_others_not() -> None:
    """``on_one_line``: the same two-waypoint path for both; another path, or a bent one, not."""
    grid = load_scenario(DEMO_SCENARIO).grid()
    a, b = _leg(0.0, 10.0, 0.0, 30.0), _leg(30.0, 5.0, 0.0, 30.0)
    assert len(ROUTE.waypoints) == 2
    assert on_one_line(a, b) and on_one_line(b, a)
    other = PathLeg("car", 0.0, grid.route("south_north"), 0.0, 10.0, 0.0, 30.0)
    assert not on_one_line(a, other) and not on_one_line(other, a)
    turn = grid.route("west_north")  # three waypoints: a left turn
    assert len(turn.waypoints) == 3
    c = PathLeg("car", 0.0, turn, 0.0, 10.0, 0.0, 30.0)
    assert not on_one_line(c, c)


def test_a_pair_already_shallower_than_recover_has_recovered_at_once() -> None:
    """``after_contact`` with ``recover``: 1 cm deep, recover at 2 cm: "recovered" at t0.

    Its docstring: with ``recover`` the level above is -recover, and a start already past
    a level ends the search there; without ``recover`` that pair is still in contact.
    """
    assert after_contact(lambda t: -0.01, 1.0, 2.0, 3.0, 1e-3, 0.05, recover=0.02) == (
        "recovered",
        2.0,
    )
    assert after_contact(lambda t: -0.01, 0.0, 2.0, 3.0, 1e-3, 0.05) is None


def test_a_walker_faster_than_the_car_behind_is_not_hit() -> None:
    """Car northbound at 1 m/s, walker ahead northbound at 2 m/s: closing -1 m/s, refused whole."""
    car = RigidBody(1500.0, 2500.0, (0.0, 0.0), (0.0, 1.0), 0.0, 0.0)
    walker = RigidBody(75.0, 5.0, (0.0, 2.0), (0.0, 2.0), 0.0, 0.0)
    with pytest.raises(ImpactError) as err:
        point_mass_impact(car, walker, (0.0, 1.0))
    assert str(err.value) == (
        "point_mass_impact: bodies are not approaching (closing speed along the normal "
        "must be > 0, got -1.0 m/s)"
    )
