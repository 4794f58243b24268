"""An exact first-contact oracle for the contact tests, written apart from the detector's code.

Two ways to find when two rectangles driving along routes overlap, neither of which uses
``first_contact``, ``relative_speed_bound``, the legs' bounds or ``geometry._gap``:

* :func:`polyline_overlaps` (exact): on a polyline with radius-0 corners each vehicle's
  heading is constant between corner crossings and its centre moves on a straight line with
  an arc length quadratic (then linear) in time. So between the breakpoints (the instants
  either vehicle crosses a corner or stops accelerating) the four separating axes are fixed
  and the projection of the centre-to-centre vector on each is a quadratic in time. The
  rectangles overlap exactly when, on all four axes, ``|projection| <= projected half
  extents``: quadratic inequalities whose roots give the overlap intervals in closed form.
  Positions come from the waypoints and the kinematics, re-derived here, not from ``Path``.
* :func:`sampled_overlaps` (any path, fillets included): every ``dt`` and at every given
  breakpoint the corners of both rectangles are projected on the four edge normals
  (numpy, vectorised over time); the first overlapping sample is then bisected against the
  last apart one to ``1e-7`` s. It sees every overlap lasting longer than ``dt``.

Each returns the overlap intervals ``[(start, end), ...]`` in time order: the first
``start`` is the true first contact.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from itertools import pairwise

import attrs
import numpy as np
import numpy.typing as npt

Interval = tuple[float, float]
FArray = npt.NDArray[np.float64]

BISECT = 1e-7
"""Seconds: how finely the sampled oracle bisects the start of an overlap."""


@attrs.frozen
class Drive:
    """A rectangle driving along a polyline: the same motion as a ``PathLeg``, stated anew.

    From ``t0`` the arc length is ``s0 + v0 τ + a τ²/2`` until the speed reaches ``v_limit``
    (``a > 0``) or 0 (``a < 0``), then it goes on at that speed. Before the first waypoint
    and past the last the polyline is extended straight.
    """

    waypoints: tuple[tuple[float, float], ...]
    t0: float
    s0: float
    v0: float
    a: float
    v_limit: float
    length: float
    width: float

    def t_limit(self) -> float:
        """When the acceleration stops (inf if never)."""
        if self.a > 0.0:
            if self.v0 >= self.v_limit:
                return self.t0
            return self.t0 + (self.v_limit - self.v0) / self.a
        if self.a < 0.0:
            return self.t0 + self.v0 / -self.a
        return math.inf

    def kinematics(self, t: float) -> tuple[float, float, float]:
        """``(s, ds/dt, d²s/dt²/2)`` at ``t`` (for ``t >= t0``): the local quadratic of s."""
        tl = self.t_limit()
        tau = t - self.t0
        if t < tl:
            return (
                self.s0 + self.v0 * tau + 0.5 * self.a * tau * tau,
                self.v0 + self.a * tau,
                0.5 * self.a,
            )
        dl = tl - self.t0
        v_end = max(self.v_limit, self.v0) if self.a > 0.0 else (0.0 if self.a < 0.0 else self.v0)
        s_lim = self.s0 + self.v0 * dl + 0.5 * self.a * dl * dl
        return s_lim + v_end * (t - tl), v_end, 0.0

    def s(self, t: FArray) -> FArray:
        """Arc length at many times ``>= t0`` (vectorised :meth:`kinematics`)."""
        t = np.asarray(t, dtype=np.float64)
        tl = self.t_limit()
        tau = np.minimum(t, tl) - self.t0
        s = self.s0 + self.v0 * tau + 0.5 * self.a * tau * tau
        if math.isfinite(tl):
            s_lim, v_end, _ = self.kinematics(tl)
            with np.errstate(over="ignore", invalid="ignore"):  # the branch np.where drops
                s = np.where(t < tl, s, s_lim + v_end * (t - tl))
        return s

    def legs(self) -> tuple[list[float], list[tuple[float, float]], list[tuple[float, float]]]:
        """Cumulative arc length at each waypoint, each leg's start point and unit direction."""
        cum, starts, dirs = [0.0], [], []
        for (x0, y0), (x1, y1) in zip(self.waypoints, self.waypoints[1:], strict=False):
            ln = math.hypot(x1 - x0, y1 - y0)
            starts.append((x0, y0))
            dirs.append(((x1 - x0) / ln, (y1 - y0) / ln))
            cum.append(cum[-1] + ln)
        return cum, starts, dirs

    def crossings(self, t_from: float, t_to: float) -> list[float]:
        """Times in (t_from, t_to) at which the arc length reaches a corner's."""
        cum = self.legs()[0]
        out = []
        for corner in cum[1:-1]:
            t = _first_reach(self, corner, t_from, t_to)
            if t is not None:
                out.append(t)
        tl = self.t_limit()
        if t_from < tl < t_to:
            out.append(tl)
        return out


def _first_reach(d: Drive, target: float, t_from: float, t_to: float) -> float | None:
    """Earliest t in (t_from, t_to) with s(t) = target (s is non-decreasing), by bisection."""
    if d.kinematics(t_from)[0] >= target or d.kinematics(t_to)[0] < target:
        return None
    lo, hi = t_from, t_to
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if mid <= lo or mid >= hi:
            break
        if d.kinematics(mid)[0] >= target:
            hi = mid
        else:
            lo = mid
    return hi


def _segment(cum: Sequence[float], s: float) -> int:
    """Index of the polyline leg that holds arc length ``s`` (the later one at a corner)."""
    k = 0
    while k + 1 < len(cum) - 1 and s >= cum[k + 1]:
        k += 1
    return k


def _roots(c0: float, c1: float, c2: float) -> list[float]:
    """Real roots of c0 + c1 τ + c2 τ² (any degree), not sorted."""
    if c2 == 0.0 or abs(c2) < 1e-300:
        return [] if c1 == 0.0 else [-c0 / c1]
    disc = c1 * c1 - 4.0 * c2 * c0
    if disc < 0.0:
        return []
    q = -0.5 * (c1 + math.copysign(math.sqrt(disc), c1))
    out = [q / c2]
    if q != 0.0:
        out.append(c0 / q)
    return out


def _nonpos(c: tuple[float, float, float], lo: float, hi: float) -> list[Interval]:
    """Where c0 + c1 τ + c2 τ² <= 0 on [lo, hi], as closed intervals (isolated points dropped)."""
    cuts = sorted({lo, hi, *(r for r in _roots(*c) if lo < r < hi)})
    out: list[Interval] = []
    for u, w in pairwise(cuts):
        m = 0.5 * (u + w)
        if c[0] + c[1] * m + c[2] * m * m <= 0.0:
            if out and out[-1][1] == u:
                out[-1] = (out[-1][0], w)
            else:
                out.append((u, w))
    return out


def _intersect(xs: list[Interval], ys: list[Interval]) -> list[Interval]:
    out = []
    for a0, a1 in xs:
        for b0, b1 in ys:
            lo, hi = max(a0, b0), min(a1, b1)
            if lo < hi:
                out.append((lo, hi))
    return sorted(out)


def polyline_overlaps(a: Drive, b: Drive, t0: float, t1: float) -> list[Interval]:
    """Exact overlap intervals in [t0, t1] of two rectangles driving on polylines.

    Args:
        a: one drive (``t0 <= `` the search start).
        b: the other.
        t0: search start (s).
        t1: search end (s).

    Returns:
        The maximal time intervals in which the rectangles overlap, in order.
    """
    breaks = sorted({t0, t1, *a.crossings(t0, t1), *b.crossings(t0, t1)})
    geo = {id(d): d.legs() for d in (a, b)}
    found: list[Interval] = []
    for ts, te in pairwise(breaks):
        if te <= ts:
            continue
        mid = 0.5 * (ts + te)
        moving = []  # per drive: position coefficients (vector c0, c1, c2 in τ = t - ts), heading
        for d in (a, b):
            cum, starts, dirs = geo[id(d)]
            k = _segment(cum, d.kinematics(mid)[0])
            s, v, half_acc = d.kinematics(ts)
            (px, py), (ex, ey) = starts[k], dirs[k]
            u = s - cum[k]
            moving.append(
                (
                    (px + u * ex, py + u * ey),
                    (v * ex, v * ey),
                    (half_acc * ex, half_acc * ey),
                    (ex, ey),
                )
            )
        (pa, va, aa, fa), (pb, vb, ab, fb) = moving
        ra, rb = (fa[1], -fa[0]), (fb[1], -fb[0])
        rel = [(pb[i] - pa[i], vb[i] - va[i], ab[i] - aa[i]) for i in (0, 1)]
        inside = [(0.0, te - ts)]
        for n in (fa, ra, fb, rb):
            reach = (
                0.5 * a.length * abs(fa[0] * n[0] + fa[1] * n[1])
                + 0.5 * a.width * abs(ra[0] * n[0] + ra[1] * n[1])
                + 0.5 * b.length * abs(fb[0] * n[0] + fb[1] * n[1])
                + 0.5 * b.width * abs(rb[0] * n[0] + rb[1] * n[1])
            )
            q = [rel[0][j] * n[0] + rel[1][j] * n[1] for j in range(3)]
            upper = _nonpos((q[0] - reach, q[1], q[2]), 0.0, te - ts)  # q <= reach
            lower = _nonpos((-q[0] - reach, -q[1], -q[2]), 0.0, te - ts)  # q >= -reach
            inside = _intersect(inside, _intersect(upper, lower))
            if not inside:
                break
        for lo, hi in inside:
            lo, hi = ts + lo, ts + hi
            if found and found[-1][1] >= lo - 1e-12:
                found[-1] = (found[-1][0], max(found[-1][1], hi))
            else:
                found.append((lo, hi))
    return found


# ---------------------------------------------------------------------------- sampling


def _corners(x: FArray, y: FArray, h_deg: FArray, length: float, width: float) -> FArray:
    """Corners, shape (n, 4, 2), of rectangles at centre (x, y), heading h (deg from north, cw)."""
    h = np.radians(h_deg)
    f = np.stack([np.sin(h), np.cos(h)], axis=-1) * (length / 2)
    r = np.stack([np.cos(h), -np.sin(h)], axis=-1) * (width / 2)
    c = np.stack([x, y], axis=-1)
    return np.stack([c + f - r, c + f + r, c - f + r, c - f - r], axis=1)


def overlapping(
    pa: FArray, dims_a: Sequence[float], pb: FArray, dims_b: Sequence[float]
) -> npt.NDArray[np.bool_]:
    """Vectorised separating-axis test on corner projections: True where the rectangles meet.

    Args:
        pa: poses (n, 3) of a: x, y, heading in degrees.
        dims_a: (length, width) of a.
        pb: poses (n, 3) of b.
        dims_b: (length, width) of b.
    """
    ca = _corners(pa[:, 0], pa[:, 1], pa[:, 2], *dims_a)
    cb = _corners(pb[:, 0], pb[:, 1], pb[:, 2], *dims_b)
    meet = np.ones(len(pa), dtype=bool)
    for corners in (ca, cb):
        for e0, e1 in ((0, 1), (1, 2)):
            edge = corners[:, e1] - corners[:, e0]
            n = np.stack([-edge[:, 1], edge[:, 0]], axis=-1)
            proj_a = np.einsum("nkd,nd->nk", ca, n)
            proj_b = np.einsum("nkd,nd->nk", cb, n)
            meet &= (proj_a.max(axis=1) >= proj_b.min(axis=1)) & (
                proj_b.max(axis=1) >= proj_a.min(axis=1)
            )
    return meet


Poses = Callable[[FArray], FArray]
"""Times (n,) -> poses (n, 3)."""


def sampled_overlaps(
    poses_a: Poses,
    dims_a: Sequence[float],
    poses_b: Poses,
    dims_b: Sequence[float],
    t0: float,
    t1: float,
    dt: float,
    breaks: Sequence[float] = (),
) -> list[Interval]:
    """Overlap intervals in [t0, t1] seen by sampling every ``dt`` and at each breakpoint.

    Each breakpoint is sampled with the float just before it, so a pose that jumps there is
    seen on both sides. Starts and ends are bisected to :data:`BISECT`.
    """
    n = max(1, math.ceil((t1 - t0) / dt))
    extra = [u for b in breaks if t0 < b <= t1 for u in (math.nextafter(b, -math.inf), b)]
    ts = np.unique(np.concatenate([np.linspace(t0, t1, n + 1), np.asarray(extra, dtype=float)]))
    hit = overlapping(poses_a(ts), dims_a, poses_b(ts), dims_b)

    def meets(t: float) -> bool:
        u = np.array([t])
        return bool(overlapping(poses_a(u), dims_a, poses_b(u), dims_b)[0])

    def edge(apart: float, touching: float) -> float:
        while abs(touching - apart) > BISECT:
            m = 0.5 * (apart + touching)
            if meets(m):
                touching = m
            else:
                apart = m
        return touching

    out: list[Interval] = []
    k = 0
    while k < len(ts):
        if not hit[k]:
            k += 1
            continue
        start = float(ts[k]) if k == 0 else edge(float(ts[k - 1]), float(ts[k]))
        j = k
        while j + 1 < len(ts) and hit[j + 1]:
            j += 1
        end = float(ts[j]) if j + 1 == len(ts) else edge(float(ts[j + 1]), float(ts[j]))
        out.append((start, end))
        k = j + 1
    return out
