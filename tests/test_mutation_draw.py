"""benchmarks.mutmut_runner.draw: a seeded draw in selection order, independent of the equivalents list."""

from __future__ import annotations

import random

from benchmarks.mutation_targets import equivalents
from benchmarks.mutmut_runner import draw, sample


def test_a_draw_is_random_sample_of_the_sorted_pool_in_selection_order() -> None:
    """Law: draw(pool, s, k) is random.Random(s).sample(sorted(pool), k), whatever the pool's order.

    Python's random.sample returns "the resulting list in selection order so that all
    sub-slices will also be valid random samples" (its documentation): the batches of a
    draw, taken in order, are each uniform samples.
    """
    pool = [f"m.f__mutmut_{i}" for i in range(500)]
    shuffled = pool[::-1]
    assert draw(shuffled, 18, 40) == random.Random(18).sample(sorted(pool), 40)
    assert draw(pool, 18, 40) == draw(shuffled, 18, 40)
    assert len(set(draw(pool, 3, 200))) == 200
    assert sorted(draw(pool, 7, 600)) == sorted(pool)  # more than the pool: all of it


def test_equivalents_stay_in_the_pool_of_a_draw() -> None:
    """Listing a mutant as equivalent must not change a later seeded draw (it is reported apart)."""
    listed = sorted(equivalents())[:30]
    pool = [*listed, *(f"m.f__mutmut_{i}" for i in range(200))]
    drawn = draw(pool, 0, 230)
    assert set(listed) <= set(drawn)
    assert sample(pool, 0, 230) == sorted(set(pool) - set(equivalents()))
