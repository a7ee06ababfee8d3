"""The fixed stage: the floor a learned tuner must beat. The tuned parameters are searched as
constants (one setting for every scene) on training worlds only, with CMA-ES over the tuning
face's action box [-1, 1]^k (the same linear map onto the parameter ranges), each candidate
scored by barn-eval's mean BARN score. The best few are re-run on the validation worlds and
the best of those is the fixed setting; Table I evaluates it as the row Fixed+FC.

CMA-ES is the (mu/mu_w, lambda) form with rank-one and rank-mu updates and cumulative
step-size adaptation, in the standard settings of Hansen's tutorial ("The CMA Evolution
Strategy: A Tutorial", 2016): weights log(mu + 1/2) - log(i), c_c, c_sigma, c_1, c_mu and
d_sigma from the dimension and mu_eff. It starts from the untuned stack's setting."""

from __future__ import annotations

import csv
import math
import pathlib
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from barn_gym.actions import parameter_values


@dataclass
class Candidate:
    generation: int
    x: np.ndarray                      # the action (clipped to [-1, 1]) that was evaluated
    fitness: float                     # the search's score (higher is better)
    details: dict[str, float] = field(default_factory=dict)


def cma_es(evaluate: Callable[[np.ndarray, int], tuple[float, dict[str, float]]], start: Sequence[float],
           sigma: float, population: int, generations: int, seed: int) -> list[Candidate]:
    """Maximises evaluate(x, generation) over x in [-1, 1]^n (candidates outside are
    clipped before evaluation; the search's own samples stay unclipped). Returns every
    evaluated candidate in order."""
    rng = np.random.default_rng(seed)
    n = len(start)
    mean = np.clip(np.asarray(start, float), -1.0, 1.0)
    lam = population
    mu = lam // 2
    weights = math.log(mu + 0.5) - np.log(np.arange(1, mu + 1))
    weights /= weights.sum()
    mueff = 1.0 / float((weights**2).sum())
    cc = (4 + mueff / n) / (n + 4 + 2 * mueff / n)
    cs = (mueff + 2) / (n + mueff + 5)
    c1 = 2 / ((n + 1.3) ** 2 + mueff)
    cmu = min(1 - c1, 2 * (mueff - 2 + 1 / mueff) / ((n + 2) ** 2 + mueff))
    damps = 1 + 2 * max(0.0, math.sqrt((mueff - 1) / (n + 1)) - 1) + cs
    chi_n = math.sqrt(n) * (1 - 1 / (4 * n) + 1 / (21 * n * n))
    cov = np.eye(n)
    pc, ps = np.zeros(n), np.zeros(n)
    evaluated: list[Candidate] = []
    for generation in range(generations):
        eigenvalues, basis = np.linalg.eigh(cov)
        scale = np.sqrt(np.maximum(eigenvalues, 1e-20))
        z = rng.standard_normal((lam, n))
        y = z @ (basis * scale).T                      # ~ N(0, C)
        samples = mean + sigma * y
        scored = []
        for k in range(lam):
            x = np.clip(samples[k], -1.0, 1.0)
            fitness, details = evaluate(x, generation)
            evaluated.append(Candidate(generation, x, fitness, details))
            scored.append(fitness)
        order = np.argsort(-np.asarray(scored), kind="stable")[:mu]
        y_w = weights @ y[order]
        mean = mean + sigma * y_w
        inv_sqrt = basis @ np.diag(1 / scale) @ basis.T
        ps = (1 - cs) * ps + math.sqrt(cs * (2 - cs) * mueff) * inv_sqrt @ y_w
        norm = float(np.linalg.norm(ps))
        hsig = norm / math.sqrt(1 - (1 - cs) ** (2 * (generation + 1))) / chi_n < 1.4 + 2 / (n + 1)
        pc = (1 - cc) * pc + (math.sqrt(cc * (2 - cc) * mueff) * y_w if hsig else 0.0)
        rank_mu = (weights[:, None, None] * np.einsum("ki,kj->kij", y[order], y[order])).sum(axis=0)
        cov = ((1 - c1 - cmu) * cov + c1 * (np.outer(pc, pc) + (0.0 if hsig else cc * (2 - cc)) * cov)
               + cmu * rank_mu)
        cov = (cov + cov.T) / 2
        sigma *= math.exp((cs / damps) * (norm / chi_n - 1))
    return evaluated


def write_search(candidates: list[Candidate], names: Sequence[str], low: Sequence[float],
                 high: Sequence[float], path: pathlib.Path, whole: Sequence[bool] | None = None) -> None:
    keys = sorted({k for c in candidates for k in c.details})
    with open(path, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["generation", *[f"action_{n}" for n in names], *names, "fitness", *keys])
        for c in candidates:
            writer.writerow([c.generation, *[f"{a:.6f}" for a in c.x],
                             *[f"{v:.6g}" for v in parameter_values(c.x, low, high, whole)], f"{c.fitness:.6g}",
                             *[f"{c.details.get(k, float('nan')):.6g}" for k in keys]])
