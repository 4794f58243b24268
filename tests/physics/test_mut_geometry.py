"""A rectangle's dimensions: > 0 and finite, each from both sides, in every function that takes them.

The rule and message form are ``geometry``'s: ``"<who>: 'length' must be > 0 and finite (got
<value>)"``, where ``who`` names the function (and the body, for a pair).
"""

from __future__ import annotations

import math

import pytest

from atomic_models.physics.geometry import GeometryError, corners, separation

TINY = math.nextafter(0.0, 1.0)
BAD = [0.0, -0.0, -TINY, -1.0, math.inf, -math.inf, math.nan]


@pytest.mark.parametrize("value", BAD)
@pytest.mark.parametrize("side", ["length", "width"])
def test_a_bad_dimension_is_refused_by_name(value: float, side: str) -> None:
    """Zero, negative, infinite and NaN lengths and widths fail with the whole message."""
    dims = (value, 2.0) if side == "length" else (4.0, value)
    with pytest.raises(GeometryError) as caught:
        corners((0.0, 0.0, 0.0), *dims)
    assert str(caught.value) == f"corners: {side!r} must be > 0 and finite (got {value!r})"
    with pytest.raises(GeometryError) as caught:
        separation((0.0, 0.0, 0.0), (4.0, 2.0), (10.0, 0.0, 0.0), dims)
    assert str(caught.value) == f"separation: b: {side!r} must be > 0 and finite (got {value!r})"


@pytest.mark.parametrize("value", [TINY, 1e-300, 1.0, 1e300])
def test_any_positive_finite_dimension_is_taken(value: float) -> None:
    """The smallest positive float and huge finite ones are valid dimensions."""
    assert len(corners((0.0, 0.0, 0.0), value, value)) == 4
    assert separation((0.0, 0.0, 0.0), (value, value), (1e301, 0.0, 0.0), (4.0, 2.0)) > 0.0
