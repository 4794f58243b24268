"""first_contact's bisections and its contact normal, pinned on hand-worked geometries.

Every answer here is worked by hand from the docstrings of ``Contact`` and ``first_contact``
(no code of ``contact.py`` or ``geometry.py`` computes them): two rectangles sliding without
turning, so the separating-axis gap is a straight line in time, on power-of-two times so that
each bisection step is exact in floating point.
"""

from __future__ import annotations

import math

import attrs
import pytest

from atomic_models.physics.contact import Contact, Feature, first_contact


@attrs.frozen
class Slide:
    """A rectangle sliding at a constant velocity without turning (pose = p0 + v t)."""

    length: float
    width: float
    x0: float
    y0: float
    heading: float = 0.0
    vx: float = 0.0
    vy: float = 0.0

    def pose_at(self, t: float) -> tuple[float, float, float]:
        """(x, y, heading) at ``t``."""
        return (self.x0 + self.vx * t, self.y0 + self.vy * t, self.heading)

    def speed_bound(self, t0: float, t1: float) -> float:
        """The true speed (it never changes)."""
        return math.hypot(self.vx, self.vy)


def at_rest(length: float, width: float, x: float, y: float, heading: float = 0.0) -> Contact:
    """The contact of a rectangle at the origin (heading 0) and one at rest, already touching."""
    a = Slide(length, width, 0.0, 0.0)
    b = Slide(length, width, x, y, heading)
    found = first_contact(a, b, 0.0, 1.0)
    assert found is not None
    return found


def test_a_lying_speed_bound_is_bisected_to_a_tol_wide_bracket_then_refined_1024_times() -> None:
    """A 2 m square b closing at 15/16 m/s on a 40 m wide plate a from 8.25 m: T = 8.8 s.

    The bound given (0.5 m/s) is broken, so the first jump, d / 0.5 = 16.5 s, lands in the
    overlap, and so does u = 16.5 - tol / 2 = 16 s: [0, 16] was to be clear. It is bisected
    plainly to a bracket at most tol = 1 s wide: [8, 16], [8, 12], [8, 10], [8, 9] (the gap
    at 8 s is 0.75 m, and at 9 s they overlap), width exactly tol, so it stops there: t = 8.
    Then ``contact`` bisects [8, 9] ten times more, moving only its upper end (the Contact
    docstring: "bisected to about tol / 1000 after t"): t_touch is the first multiple of
    1/1024 s past 8 s at which they touch, 8 + ceil(0.8 * 1024) / 1024 = 8 + 820 / 1024.
    There b's centre is at 29.25 - 0.9375 * t_touch m, its left edge 0.000732421875 m inside
    a's right edge (x = 20): the overlap is that sliver over y in [-1, 1], its centroid half
    way. (a is wide so that b, jumping 16.5 s ahead, lands inside a and not past it.)
    """
    a = Slide(2.0, 40.0, 0.0, 0.0)
    b = Slide(2.0, 2.0, 29.25, 0.0, vx=-0.9375)
    found = first_contact(a, b, 0.0, 100.0, tol=1.0, bound=lambda u, w: 0.5)
    t_touch = 8.0 + 820 / 1024
    left = 29.25 - 0.9375 * t_touch - 1.0
    assert left == 19.999267578125  # exact: every number here is a short binary fraction
    assert found is not None
    assert (found.t, found.t_touch, found.normal) == (8.0, t_touch, (1.0, 0.0))
    assert (found.feature_a, found.feature_b) == (Feature.EDGE, Feature.EDGE)
    assert math.isclose(found.point[0], (left + 20.0) / 2, abs_tol=1e-9)
    assert math.isclose(found.point[1], 0.0, abs_tol=1e-9)


def test_a_true_bound_lands_on_the_touch_and_refines_nothing_below_it() -> None:
    """A square closing at exactly its bound from 0.75 m: the jump d / bound lands on T = 0.75 s.

    [T - tol / 2, T] is the bracket (apart at its lower end); every bisection point inside it
    is apart, so ``contact`` moves only the lower end and t_touch stays T: the edges touch
    along their whole length (a segment: its centroid is its midpoint, (1, 0)).
    """
    a = Slide(2.0, 2.0, 0.0, 0.0)
    b = Slide(2.0, 2.0, 2.75, 0.0, vx=-1.0)
    found = first_contact(a, b, 0.0, 10.0, tol=0.125)
    assert found is not None
    assert (found.t, found.t_touch, found.normal) == (0.6875, 0.75, (1.0, 0.0))
    assert (found.feature_a, found.feature_b) == (Feature.EDGE, Feature.EDGE)
    assert math.isclose(found.point[0], 1.0, abs_tol=1e-9)  # _INSIDE_EPS = 1e-9 m of slack
    assert math.isclose(found.point[1], 0.0, abs_tol=1e-7)


def test_deep_overlap_with_centres_level_along_the_least_overlap_axis_uses_centre_to_centre() -> (
    None
):
    """Two 2 m x 10 m plates (length along y at heading 0), b 0.5 m to the right of a.

    The axis of least overlap is the length axis (overlap 2 m, against 9.5 m across), and
    the centres are level along it, so the normal is the centre-to-centre direction (1, 0)
    (the Contact docstring), not the length axis (0, 1).
    """
    found = at_rest(2.0, 10.0, 0.5, 0.0)
    assert found.normal == (1.0, 0.0)
    assert (found.feature_a, found.feature_b) == (Feature.EDGE, Feature.EDGE)


def test_level_centres_on_a_rotated_pair_give_the_unit_centre_to_centre_direction() -> None:
    """The same plates both turned to 45°, b 0.5 m from a along their width axis (cos, -sin).

    The centres are level along the length axis (d . (sin 45°, cos 45°) is 0 exactly), so the
    normal is (dx, dy) / |d| = (sqrt(2) / 2, -sqrt(2) / 2), a unit vector.
    """
    s, c = math.sin(math.radians(45.0)), math.cos(math.radians(45.0))
    a = Slide(2.0, 10.0, 0.0, 0.0, 45.0)
    b = Slide(2.0, 10.0, 0.5 * c, -0.5 * s, 45.0)
    found = first_contact(a, b, 0.0, 1.0)
    assert found is not None
    nx, ny = found.normal
    assert math.isclose(nx, math.sqrt(0.5), rel_tol=1e-12)
    assert math.isclose(ny, -math.sqrt(0.5), rel_tol=1e-12)


def test_centres_count_as_level_up_to_1e_12_of_their_distance_from_both_sides() -> None:
    """Centres are "level" when |proj| <= 1e-12 |d|, on both sides of that boundary.

    b at (1, 1e-12) is level (|d| rounds to 1), so the normal is centre-to-centre, (1, 1e-12);
    one ulp further off, b is not, and the normal is the length axis (0, 1). With b at
    (2, 1e-12), 1e-12 is half the allowance (2e-12): level; at (2, 3e-12) it is not.
    """
    assert math.hypot(1.0, 1e-12) == 1.0
    assert at_rest(2.0, 10.0, 1.0, 1e-12).normal == (1.0, 1e-12)
    assert at_rest(2.0, 10.0, 1.0, math.nextafter(1e-12, 1.0)).normal == (0.0, 1.0)
    assert at_rest(2.0, 10.0, 2.0, 1e-12).normal == (1.0, 5e-13)
    assert at_rest(2.0, 10.0, 2.0, 3e-12).normal == (0.0, 1.0)


def test_the_normal_points_from_a_to_b_on_the_negative_side_too() -> None:
    """A 2 m square 1.9 m left of another: the normal is (-1, 0), still a unit vector."""
    assert at_rest(2.0, 2.0, -1.9, 0.0).normal == (-1.0, 0.0)
    assert at_rest(2.0, 2.0, 1.9, 0.0).normal == (1.0, 0.0)


def test_coincident_rectangles_take_the_positive_least_overlap_axis() -> None:
    """Two 4 m x 2 m rectangles on one pose take the least overlap axis, its positive side.

    No centre-to-centre direction exists, so the normal is the axis of least overlap (across:
    2 m against 4 m), (1, 0); the point is the common centre.
    """
    found = at_rest(4.0, 2.0, 0.0, 0.0)
    assert found.normal == (1.0, 0.0)
    assert found.point == (0.0, 0.0)


@pytest.mark.parametrize("heading_b", [75.0, -15.0])
def test_a_corner_of_a_turned_car_poking_into_a_turned_cars_front(heading_b: float) -> None:
    """A square's corner poking into a turned car's front edge: edge of a, vertex of b.

    a: 4 m x 2 m at heading 30°; b: a 2 m square at 45° to a either way (heading 75° or
    -15°), one corner poking delta = 0.01 m into a's front edge, on a's axis.

    In a's frame b's corner is at (lat 0, lon 2 - delta) and b's centre sqrt(2) m beyond it;
    the overlap is a right triangle with that apex and its base on the front edge, its
    centroid at lon 2 - delta / 3. So: normal a's heading (sin 30°, cos 30°), a's feature
    the edge, b's the vertex (one corner inside a, none of a's inside b).
    """
    delta = 0.01
    sa, ca = math.sin(math.radians(30.0)), math.cos(math.radians(30.0))
    lon = 2.0 - delta + math.sqrt(2.0)
    a = Slide(4.0, 2.0, 0.0, 0.0, 30.0)
    b = Slide(2.0, 2.0, lon * sa, lon * ca, heading_b)
    found = first_contact(a, b, 0.0, 1.0)
    assert found is not None
    assert (found.feature_a, found.feature_b) == (Feature.EDGE, Feature.VERTEX)
    assert math.isclose(found.normal[0], sa, rel_tol=1e-9)
    assert math.isclose(found.normal[1], ca, rel_tol=1e-9)
    px, py = found.point
    centroid = 2.0 - delta / 3.0
    assert math.isclose(px, centroid * sa, abs_tol=1e-9)
    assert math.isclose(py, centroid * ca, abs_tol=1e-9)
