"""The fit's choice of starts and its test of a reproduced fit, against exact oracles."""

from __future__ import annotations

import itertools

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from reconstruction import REPRODUCED, Fit, reproduced
from reconstruction.fit import REFINE_WIDTH, _basins

LO, HI = np.array([15.0, -6.0, 15.0]), np.array([110.0, 6.0, 110.0])

points = st.lists(
    st.tuples(
        st.tuples(
            st.floats(15, 110, allow_nan=False),
            st.floats(-6, 6, allow_nan=False),
            st.floats(15, 110, allow_nan=False),
        ),
        st.floats(0, 1e4, allow_nan=False),
    ),
    min_size=1,
    max_size=30,
)


def _far(a: tuple[float, ...], b: tuple[float, ...]) -> bool:
    return bool(np.max(np.abs(np.subtract(a, b)) / (HI - LO)) > REFINE_WIDTH)


@given(points, st.integers(1, 5))
def test_basins_are_the_greedy_distinct_lowest(seen: list, count: int) -> None:
    """Law: the starts are the lowest candidate, then each next-lowest distinct one.

    Distinct: farther than REFINE_WIDTH of the bounds (max-norm) from all kept before; at
    most ``count`` of them. The oracle walks the candidates by (cost, order seen), written out here without numpy's
    vector code: every kept pair is far apart, and every candidate left out is near a kept
    one of lower or equal cost (or the list was full).
    """
    got = _basins(seen, LO, HI, count)
    order = sorted(seen, key=lambda p: p[1])
    assert got[0] == order[0][0]
    assert len(got) <= count
    for a, b in itertools.combinations(got, 2):
        assert _far(a, b)
    kept: list[tuple[float, ...]] = []
    for x, _ in order:
        if len(kept) == count:
            break
        if all(_far(x, k) for k in kept):
            kept.append(x)
    assert got == kept


def test_reproduced_at_the_limit_from_both_sides() -> None:
    """A fit reproduces the evidence when every normalised residual is within REPRODUCED sigma.

    The limit itself included (the report's verdict uses the same rule).
    """
    assert reproduced(Fit((1.0,), 0.0, (REPRODUCED, -REPRODUCED, 0.0), 0))
    assert not reproduced(Fit((1.0,), 0.0, (0.0, np.nextafter(REPRODUCED, 4.0)), 0))
    assert not reproduced(Fit((1.0,), 0.0, (-np.nextafter(REPRODUCED, 4.0),), 0))


def test_restart_progress_counts_on_across_the_restarts() -> None:
    """Restart r (from 1) of R reports generation g as (r − 1)·maxiter + g of R·maxiter.

    The CLI draws one bar for all restarts; its total is the ``restarts`` asked for.
    """
    from reconstruction.fit import _offset

    told: list[tuple[str, int, int]] = []
    _offset(lambda *a: told.append(a), 1, 20, 3)("restart", 5, 20)
    _offset(lambda *a: told.append(a), 0, 20, 1)("restart", 20, 20)
    assert told == [("restart", 25, 60), ("restart", 20, 20)]
