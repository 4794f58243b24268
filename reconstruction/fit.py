"""The best fit: a global search (differential evolution) polished by bounded least squares."""

from __future__ import annotations

import functools
from collections.abc import Callable, Sequence
from typing import Any

import attrs
import numpy as np
import numpy.typing as npt
from scipy.optimize import differential_evolution, least_squares

from .case import Case
from .evidence import residual_vector
from .forward import simulate_candidate
from .parallel import ordered_map

__all__ = ["REPRODUCED", "Fit", "fit", "refine", "refit", "reproduced", "residuals"]

Progress = Callable[[str, int, int], None]
"""``progress(stage, done, total)``: told as the search goes (the CLI draws it)."""

DIFF_STEP = 1e-4
"""Relative finite-difference step of the Jacobian: above the simulator's contact-time noise."""

REFINE_WIDTH = 0.1
"""Half-width of the local search's box around the polished fit, as a fraction of each
unknown's bounds (±9.5 km/h on a 15–110 km/h speed range)."""

ZOOM_WIDTH = 0.02
"""Half-width of the second, narrower local search (±1.9 km/h on a 15–110 km/h range), run
unless the fit is already exact (``EXACT``)."""

EXACT = 1e-9
"""A cost at or below this reproduces the evidence to rounding: no narrower search."""

REFINE_GENERATIONS = 12
"""Generations of the local search (differential evolution in that box)."""

REFINE_POLISHES = 3
"""How many of the local search's best members are polished by least squares."""

BASINS = 4
"""How many distinct basins of the global search's evaluations are polished (the best first)."""

RESTARTS = 2
"""Further global searches (other seeds, twice the population) while the fit does not reproduce
the evidence (``reproduced``)."""

REPRODUCED = 3.0
"""The evidence counts as reproduced when every residual is within this many sigmas."""


def residuals(
    case: Case, x: Sequence[float] | npt.NDArray[np.float64], measured: list[float] | None = None
) -> npt.NDArray[np.float64]:
    """Normalised residuals of candidate ``x`` against the case's (or ``measured``) evidence."""
    run = simulate_candidate(case, case.values(x))
    return np.asarray(residual_vector(case.evidence, run, measured), dtype=float)


@attrs.frozen
class Fit:
    """A solution: the unknowns, its cost ``0.5 Σ r²``, its residuals, its simulator runs.

    The runs count the Jacobian's finite-difference runs too.
    """

    x: tuple[float, ...]
    cost: float
    residuals: tuple[float, ...]
    evaluations: int


def reproduced(best: Fit) -> bool:
    """Whether every normalised residual of ``best`` is within ``REPRODUCED`` sigmas."""
    return all(abs(r) <= REPRODUCED for r in best.residuals)


def _bounds(case: Case) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    lo = np.array([u.low for u in case.unknowns])
    hi = np.array([u.high for u in case.unknowns])
    return lo, hi


def refit(
    case: Case,
    x0: Sequence[float],
    measured: list[float] | None = None,
    max_nfev: int | None = None,
    tol: float = 1e-8,
) -> Fit:
    """Bounded least squares (scipy ``least_squares``, trust-region reflective) from ``x0``.

    Args:
        case: the case.
        x0: the start, inside the bounds.
        measured: evidence values to fit instead of the case's (a Monte Carlo draw).
        max_nfev: most residual evaluations (``None``: scipy's default).
        tol: scipy's ``ftol``, ``xtol`` and ``gtol``.
    """
    lo, hi = _bounds(case)
    start = np.clip(np.asarray(x0, dtype=float), lo, hi)
    runs = [0]

    def fun(x: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        runs[0] += 1
        return residuals(case, x, measured)

    res = least_squares(
        fun,
        start,
        bounds=(lo, hi),
        x_scale=hi - lo,
        diff_step=DIFF_STEP,
        max_nfev=max_nfev,
        method="trf",
        ftol=tol,
        xtol=tol,
        gtol=tol,
    )
    return Fit(
        tuple(float(v) for v in res.x),
        float(res.cost),
        tuple(float(v) for v in res.fun),
        runs[0],
    )


def _cost(case: Case, x: npt.NDArray[np.float64]) -> float:
    r = residuals(case, x)
    return float(r @ r)


def fit(
    case: Case,
    progress: Progress | None = None,
    popsize: int = 6,
    maxiter: int = 20,
    executor: Any = None,
    workers: int = 1,
    local: bool = True,
    restarts: int = RESTARTS,
) -> Fit:
    """The unknowns that best reproduce the evidence.

    A differential-evolution search over the bounds (Sobol start, seeded by ``case.seed``,
    on the summed squared residuals) finds the basins; ``refit`` polishes the best candidate
    of each of the ``BASINS`` lowest distinct ones (``_basins``); ``refine`` searches the box
    around the lowest polished fit for a lower tooth of the cost's comb, then (unless the fit
    is exact, ``EXACT``) a box five times narrower (``ZOOM_WIDTH``). While that fit does
    not reproduce the evidence (``reproduced``), up to ``restarts`` further global searches
    run (seeds ``case.seed + 1, …``, twice the population), each polished and refined the
    same way, and the lowest cost of all is returned. Evidence that no candidate reproduces
    still ends here: the fit with the smallest cost is returned.

    Args:
        case: the case.
        progress: told after each generation (stages ``"search"``, ``"restart"``,
            ``"refine"``) and when each polish ends.
        popsize: population per unknown of the first global search.
        maxiter: most generations of each global search.
        executor: a ``sweeps.executors`` executor for the generations' candidates
            (``None``: this process); the result does not depend on it.
        workers: how many chunks a generation is split into on ``executor``.
        local: run the local search (``refine``); ``False`` gives the fit as it was before
            that stage existed (benchmarks compare the two).
        restarts: most further global searches while the evidence is not reproduced.
    """
    lo, hi = _bounds(case)
    best: Fit | None = None
    runs = 0
    for attempt in range(1 + restarts):
        told = (
            progress
            if attempt == 0 or progress is None
            else _offset(progress, attempt - 1, maxiter, restarts)
        )
        result, spent, seen = _evolve(
            case,
            lo,
            hi,
            "search" if attempt == 0 else "restart",
            told,
            popsize * (2 if attempt else 1),
            maxiter,
            executor,
            workers,
            seed=case.seed + attempt,
        )
        starts = _basins(seen, lo, hi, BASINS)
        polished: list[Fit] = ordered_map(executor, functools.partial(refit, case), starts, workers)
        if progress is not None:
            progress("polish", 1, 1)
        runs += spent + sum(p.evaluations for p in polished)
        found = min(polished, key=lambda p: p.cost)  # the first of equal costs: a stable choice
        if found.cost > 0.5 * result.fun:  # the polish never should, but keep the better
            r = residuals(case, result.x)
            found = Fit(tuple(float(v) for v in result.x), 0.5 * float(r @ r), tuple(r), 0)
        found = attrs.evolve(found, evaluations=0)
        if local:
            found = refine(case, found, progress, executor=executor, workers=workers)
            if found.cost > EXACT:
                found = refine(
                    case, found, progress, executor=executor, workers=workers, width=ZOOM_WIDTH
                )
        runs += found.evaluations
        if best is None or found.cost < best.cost:
            best = found
        if reproduced(best):
            break
    assert best is not None
    return attrs.evolve(best, evaluations=runs)


def _offset(progress: Progress, done: int, maxiter: int, restarts: int) -> Progress:
    """``progress`` for restart ``done + 1`` of ``restarts``: its generations after the earlier ones'."""

    def told(stage: str, generation: int, total: int) -> None:
        progress(stage, done * maxiter + generation, restarts * maxiter)

    return told


def _basins(
    seen: list[tuple[tuple[float, ...], float]], lo: Any, hi: Any, count: int
) -> list[tuple[float, ...]]:
    """The best candidate of each of the ``count`` lowest distinct basins among ``seen``.

    Candidates are taken in order of cost (the first of equal costs), each kept if it lies
    more than ``REFINE_WIDTH`` of the bounds (in every unknown's own scale, max-norm) from
    every one kept before: the lowest is always first. A comb-shaped cost (secondary
    impacts) has its true basin among the global search's good candidates more often than
    at its single best one (round trip case 81: the fourth).
    """
    scale = np.asarray(hi, dtype=float) - np.asarray(lo, dtype=float)
    kept: list[npt.NDArray[np.float64]] = []
    for x, _ in sorted(seen, key=lambda p: p[1]):
        point = np.asarray(x, dtype=float)
        if all(np.max(np.abs(point - k) / scale) > REFINE_WIDTH for k in kept):
            kept.append(point)
            if len(kept) == count:
                break
    return [tuple(float(v) for v in k) for k in kept]


def _evolve(
    case: Case,
    lo: Any,
    hi: Any,
    stage: str,
    progress: Progress | None,
    popsize: int,
    maxiter: int,
    executor: Any,
    workers: int,
    x0: Any = None,
    seed: int | None = None,
) -> tuple[Any, int, list[tuple[tuple[float, ...], float]]]:
    """A seeded differential evolution over ``[lo, hi]`` (Sobol start, optionally with ``x0``).

    Each generation's candidates are evaluated in order on ``executor`` (the result does
    not depend on it) and ``progress`` is told ``(stage, generation, maxiter)``. Returns
    scipy's result, the number of simulator runs it took and every candidate it evaluated
    with its cost. ``seed``: ``case.seed`` if ``None``.
    """
    seen: list[tuple[tuple[float, ...], float]] = []
    generation = [0]

    def evaluate(fn: Callable[[Any], float], xs: Any) -> list[float]:
        xs = [tuple(float(v) for v in x) for x in xs]
        costs: list[float] = ordered_map(executor, fn, xs, workers)
        seen.extend(zip(xs, costs, strict=True))
        return costs

    def told(*_: object) -> bool:
        generation[0] += 1
        if progress is not None:
            progress(stage, generation[0], maxiter)
        return False

    result = differential_evolution(
        functools.partial(_cost, case),
        list(zip(lo, hi, strict=True)),
        seed=case.seed if seed is None else seed,
        popsize=popsize,
        maxiter=maxiter,
        init="sobol",
        x0=x0,
        polish=False,
        tol=1e-6,
        callback=told,
        workers=evaluate,
        updating="deferred",
    )
    return result, len(seen), seen


def refine(
    case: Case,
    best: Fit,
    progress: Progress | None = None,
    popsize: int = 6,
    maxiter: int = REFINE_GENERATIONS,
    executor: Any = None,
    workers: int = 1,
    width: float = REFINE_WIDTH,
) -> Fit:
    """A local search around a polished fit: the tooth of the comb next to it may be lower.

    Secondary impacts make the cost a comb of narrow local minima a fraction of a km/h
    apart (docs/guides/reconstruction.md); a least-squares polish stops in the tooth it
    starts in, and the global search, spread over the whole bounds, samples the teeth
    near its best too sparsely to tell them apart. This runs a second differential
    evolution in the box ``best ± width`` of the bounds (Sobol start that includes
    ``best``, seeded by ``case.seed``), polishes its ``REFINE_POLISHES`` best members by
    least squares (in parallel on ``executor``) and returns the lowest cost found, ``best``
    itself if nothing is lower. It depends on ``best.x`` only, not on how it was found.

    Args:
        case: the case.
        best: the fit to refine (its ``evaluations`` are carried over).
        progress: told after each generation (stage ``"refine"``, ``"zoom"`` for a
            narrower ``width``) and when the polishes end.
        popsize: population per unknown.
        maxiter: most generations.
        executor: a ``sweeps.executors`` executor (``None``: this process).
        workers: chunks a generation is split into on ``executor``.
        width: the box's half-width, a fraction of each unknown's bounds.
    """
    lo, hi = _bounds(case)
    x0 = np.asarray(best.x, dtype=float)
    half = width * (hi - lo)
    box_lo, box_hi = np.maximum(x0 - half, lo), np.minimum(x0 + half, hi)
    result, spent, _ = _evolve(
        case,
        box_lo,
        box_hi,
        "refine" if width == REFINE_WIDTH else "zoom",
        progress,
        popsize,
        maxiter,
        executor,
        workers,
        x0,
    )
    order = np.argsort(result.population_energies, kind="stable")
    starts = [tuple(float(v) for v in result.population[i]) for i in order[:REFINE_POLISHES]]
    polished: list[Fit] = ordered_map(executor, functools.partial(refit, case), starts, workers)
    if progress is not None:
        progress("polish", 1, 1)
    runs = best.evaluations + spent + sum(p.evaluations for p in polished)
    lowest = min(polished, key=lambda p: p.cost)  # the first of equal costs: a stable choice
    chosen = lowest if lowest.cost < best.cost else best
    return attrs.evolve(chosen, evaluations=runs)
