"""The parameter validators, each rule from both sides of its boundary, every message whole.

The answers come from the validators' docstrings (``finite``: not NaN, not ±inf; ``positive``:
> 0, finite unless ``allow_inf``; ``at_least``: >= low; ``in_range``: in [low, high]; a bool
is not a number) and ``FieldError``'s message form, ``"<owner>: '<field>' must be <rule>
(got <value>)"``.
"""

from __future__ import annotations

import math
from typing import Any

import attrs
import pytest

from atomic_models.physics.validators import (
    FieldError,
    at_least,
    finite,
    in_range,
    is_number,
    positive,
    positive_or_none,
)
from devs_crash.errors import ModelError

INF, NAN = math.inf, math.nan
TINY = math.nextafter(0.0, 1.0)


class PartError(ValueError):
    """An error kind of some model (as ImpactError is the impact's)."""


def make_part() -> type:
    """A model's parameters, one field per validator.

    Made inside each test: the validators are then built while a test runs, so that mutmut
    (which maps each function to the tests that call it) sees these tests reach them; a
    class made at import time builds its validators before any test starts.
    """

    @attrs.frozen
    class Part:
        fin: Any = attrs.field(default=1.0, validator=finite())
        pos: Any = attrs.field(default=1.0, validator=positive())
        pos_inf: Any = attrs.field(default=1.0, validator=positive(allow_inf=True))
        opt: Any = attrs.field(default=None, validator=positive_or_none())
        low: Any = attrs.field(default=2.0, validator=at_least(-1.5))
        low_inf: Any = attrs.field(default=2.0, validator=at_least(0.0, allow_inf=True))
        span: Any = attrs.field(default=0.5, validator=in_range(0.0, 1.0))
        own: Any = attrs.field(default=1.0, validator=positive(PartError))

    return Part


def message(field: str, rule: str, value: Any) -> str:
    """FieldError's message for a field of ``Part``."""
    return f"Part: {field!r} must be {rule} (got {value!r})"


def test_numbers_are_ints_and_floats_but_not_bools() -> None:
    """``is_number``: int and float yes; bool, str, None, complex no."""
    assert is_number(3) and is_number(-0.0) and is_number(INF) and is_number(NAN)
    assert not any(is_number(v) for v in (True, False, "1", None, 1j))


@pytest.mark.parametrize(
    ("field", "good", "bad", "rule"),
    [
        ("fin", [-1e308, 0.0, 5, -7], [INF, -INF, NAN, True, "1", None], "finite"),
        ("pos", [TINY, 1, 1e308], [0.0, -0.0, -1, INF, NAN, True, "2"], "finite and > 0"),
        ("pos_inf", [TINY, INF, 3], [0.0, -1.0, -INF, NAN, True], "> 0"),
        (
            "low",
            [-1.5, math.nextafter(-1.5, 0.0), 10],
            [math.nextafter(-1.5, -2.0), -2, INF, NAN, False],
            ">= -1.5",
        ),
        ("low_inf", [0.0, 0, INF], [-TINY, -INF, NAN, True], ">= 0"),
        (
            "span",
            [0.0, 1.0, 1, 0, 0.5],
            [-TINY, math.nextafter(1.0, 2.0), NAN, True, None],
            "in [0, 1]",
        ),
    ],
)
def test_each_rule_from_both_sides_with_its_whole_message(
    field: str, good: list[Any], bad: list[Any], rule: str
) -> None:
    """Values on the boundary and just inside pass; just outside, NaN, bools fail, named whole."""
    Part = make_part()
    for value in good:
        assert getattr(Part(**{field: value}), field) == value
    for value in bad:
        with pytest.raises(FieldError) as caught:
            Part(**{field: value})
        assert str(caught.value) == message(field, rule, value)
        err = caught.value
        assert (err.owner, err.field, err.rule) == ("Part", field, rule)
        assert err.value is value


def test_positive_or_none_takes_none_or_a_finite_positive_number() -> None:
    """None is "unknown"; otherwise the rule is ``positive``'s, with its message."""
    Part = make_part()
    assert Part(opt=None).opt is None
    assert Part(opt=TINY).opt == TINY
    for value in (0.0, -1.0, INF, NAN, True):
        with pytest.raises(FieldError) as caught:
            Part(opt=value)
        assert str(caught.value) == message("opt", "finite and > 0", value)


def test_a_models_own_error_kind_is_raised_and_is_a_field_error() -> None:
    """``positive(PartError)`` raises a class that is both PartError and FieldError.

    It is named PartError, lives in PartError's module, and is the same class every time.
    """
    Part = make_part()
    with pytest.raises(PartError) as first:
        Part(own=0.0)
    with pytest.raises(FieldError) as second:
        Part(own=-1.0)
    kind = type(first.value)
    assert kind is type(second.value)
    assert issubclass(kind, PartError) and issubclass(kind, FieldError)
    assert issubclass(kind, ModelError)
    assert (kind.__name__, kind.__module__) == ("PartError", __name__)
    assert str(first.value) == message("own", "finite and > 0", 0.0)
    assert first.value.field == "own" and first.value.value == 0.0


def test_a_field_error_passed_as_the_kind_is_used_as_it_is() -> None:
    """Asking for FieldError itself (the default) raises exactly FieldError."""
    Part = make_part()
    with pytest.raises(FieldError) as caught:
        Part(pos=0)
    assert type(caught.value) is FieldError


def test_at_least_formats_its_bound_with_g() -> None:
    """The bound appears as ``format(low, "g")``: 0.25 as 0.25, 1e-06 as 1e-06, 100 as 100."""

    @attrs.frozen
    class Bounds:
        a: float = attrs.field(default=1.0, validator=at_least(0.25))
        b: float = attrs.field(default=1.0, validator=at_least(1e-6))
        c: float = attrs.field(default=200.0, validator=in_range(100, 1e6))

    for field, rule, value in (
        ("a", ">= 0.25", 0.2),
        ("b", ">= 1e-06", 0.0),
        ("c", "in [100, 1e+06]", 99.0),
    ):
        with pytest.raises(FieldError) as caught:
            Bounds(**{field: value})
        assert str(caught.value) == f"Bounds: {field!r} must be {rule} (got {value!r})"
