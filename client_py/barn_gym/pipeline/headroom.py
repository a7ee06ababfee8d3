"""How much a scene-aware setting could gain over the best constant one, estimated without
looking at the runs it is scored on: the bar a learned tuner is judged against, and whether a
world set leaves anything to learn at all.

Every candidate setting runs R times on every world (the same seeds for every candidate, so
the differences pair up). For each way of splitting the runs into two halves, the choices are
made on one half and scored on the other:

- the best constant: the candidate with the best mean score over every world;
- the per-world choice: in each world the candidate with the best mean score there;
- the shrunk per-world choice: in each world the candidate best by w x (its mean there) +
  (1 - w) x (its mean over every world): a world's few runs are noisy, so its choice leans on
  what holds everywhere (w = 1 is the plain per-world choice, w = 0 the best constant).

Their held-out figures are averaged over the splits, and the per-world choices are compared to
the best constant world by world (a paired difference: its mean and standard error over the
worlds). The in-sample oracle, every world's best candidate on all of its runs, is an upper
bound that is optimistic by construction (a maximum of noisy means) and is labelled so.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from collections.abc import Sequence

import numpy as np


@dataclasses.dataclass(frozen=True)
class Runs:
    """The candidates' runs: score and success, candidate x world x run (the same worlds and
    run seeds for every candidate)."""

    score: np.ndarray
    success: np.ndarray

    def __post_init__(self) -> None:
        if self.score.ndim != 3 or self.score.shape != self.success.shape:
            raise ValueError(f"runs must be candidate x world x run, got {self.score.shape} and "
                             f"{self.success.shape}")
        if self.score.shape[2] < 2:
            raise ValueError("the estimate needs at least 2 runs per world (half to choose, half to score)")

    @property
    def candidates(self) -> int:
        return int(self.score.shape[0])


@dataclasses.dataclass(frozen=True)
class Choice:
    """A way of choosing, scored on held-out runs (means over the splits)."""

    score: float
    success: float
    # Against the best constant, world by world (held out): the mean and standard error of
    # the per-world score difference, averaged over the splits.
    paired_difference: float = 0.0
    paired_se: float = 0.0


@dataclasses.dataclass(frozen=True)
class Headroom:
    best_constant: Choice
    per_world: Choice
    shrunk: Choice
    shrinkage: float
    in_sample_oracle: Choice  # every world's best candidate on all its runs (optimistic)
    best_constant_index: int  # the best constant on all the runs
    splits: int


def halves(runs: int) -> list[tuple[tuple[int, ...], tuple[int, ...]]]:
    """Every split of the runs into a choosing half and a scoring half (the first half of size
    floor(runs / 2), the rest scoring)."""
    size = runs // 2
    return [(chosen, tuple(r for r in range(runs) if r not in chosen))
            for chosen in itertools.combinations(range(runs), size)]


def _held_out(runs: Runs, picks: np.ndarray, scoring: Sequence[int]) -> tuple[np.ndarray, np.ndarray]:
    """Per-world held-out score and success of the candidate picked in each world."""
    worlds = np.arange(runs.score.shape[1])
    scored = list(scoring)
    score = runs.score[picks, worlds][:, scored].mean(axis=1)
    success = runs.success[picks, worlds][:, scored].mean(axis=1)
    return score, success


def estimate(runs: Runs, shrinkage: float) -> Headroom:
    """The held-out figures of the three ways of choosing, and the in-sample oracle."""
    if not 0.0 <= shrinkage <= 1.0:
        raise ValueError(f"shrinkage must be in [0, 1], got {shrinkage}")
    candidates, worlds, count = runs.score.shape
    splits = halves(count)
    totals = {name: np.zeros(4) for name in ("constant", "per_world", "shrunk")}
    for choosing, scoring in splits:
        chosen = list(choosing)
        world_means = runs.score[:, :, chosen].mean(axis=2)  # candidate x world
        overall = world_means.mean(axis=1)  # candidate
        constant = np.full(worlds, int(np.argmax(overall)))
        per_world = np.argmax(world_means, axis=0)
        shrunk = np.argmax(shrinkage * world_means + (1.0 - shrinkage) * overall[:, None], axis=0)
        base_score, base_success = _held_out(runs, constant, scoring)
        for name, picks in (("constant", constant), ("per_world", per_world), ("shrunk", shrunk)):
            score, success = _held_out(runs, picks, scoring)
            difference = score - base_score
            se = float(difference.std(ddof=1) / math.sqrt(worlds)) if worlds > 1 else 0.0
            totals[name] += [score.mean(), success.mean(), difference.mean(), se]
    n = len(splits)

    def choice(name: str) -> Choice:
        score, success, difference, se = totals[name] / n
        return Choice(float(score), float(success), float(difference), float(se))

    all_means = runs.score.mean(axis=2)
    best = np.argmax(all_means, axis=0)
    oracle_score = float(all_means[best, np.arange(worlds)].mean())
    oracle_success = float(runs.success.mean(axis=2)[best, np.arange(worlds)].mean())
    constant_all = int(np.argmax(all_means.mean(axis=1)))
    return Headroom(choice("constant"), choice("per_world"), choice("shrunk"), shrinkage,
                    Choice(oracle_score, oracle_success), constant_all, n)
