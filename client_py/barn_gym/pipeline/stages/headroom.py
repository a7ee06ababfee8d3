"""The headroom stage: what a scene-aware setting could gain over the best constant one, on the
validation worlds, before any learning (barn_gym.pipeline.headroom: the estimate). The
candidates are the fixed stage's best settings (or a grid), each run on every world of
[validate] with the same seeds -> headroom.json, headroom.md, and candidates.json (the
settings, which the eval stage also runs for Table I's per-world best constant)."""

from __future__ import annotations

import csv
import itertools
import json
import pathlib
import time
from typing import Any

import numpy as np

from barn_gym.pipeline.config import Config, ConfigError
from barn_gym.pipeline.progress import bar, log_line
from barn_gym.pipeline.stages.common import finish, need


def fixed_candidates(root: pathlib.Path, count: int) -> list[dict[str, float]]:
    """The fixed stage's `count` best distinct settings by search score, then the untuned one
    (exact from its search.json; a fixed stage of an earlier version left only the rounded
    search.csv)."""
    setting = json.loads(need(root, "fixed", "setting.json").read_text())
    names = list(setting["defaults"])
    exact = root / "fixed" / "search.json"
    if exact.is_file():
        rows = [{**c["params"], "fitness": c["fitness"]} for c in json.loads(exact.read_text())]
    else:
        with open(need(root, "fixed", "search.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
    rows.sort(key=lambda r: -float(r["fitness"]))  # a stable sort: the earlier of equals first
    chosen: list[dict[str, float]] = []
    for row in rows:
        candidate = {name: float(row[name]) for name in names}
        if candidate not in chosen:
            chosen.append(candidate)
        if len(chosen) == count:
            break
    untuned = {name: float(v) for name, v in setting["defaults"].items()}
    if untuned not in chosen:
        chosen.append(untuned)
    return chosen


def grid_candidates(root: pathlib.Path, grid: list[str]) -> list[dict[str, float]]:
    """Every combination of the grid's values, the tuned parameters it does not name at the
    untuned stack's values."""
    untuned = {name: float(v) for name, v in
               json.loads(need(root, "fixed", "setting.json").read_text())["defaults"].items()}
    axes = []
    for entry in grid:
        name, _, values = entry.partition("=")
        name = name.strip()
        if name not in untuned:
            raise ConfigError(f"headroom.grid: {name!r} is not a tuned parameter ({', '.join(untuned)})")
        axes.append((name, [float(v) for v in values.split(",")]))
    candidates = []
    for combination in itertools.product(*(v for _, v in axes)):
        candidate = dict(untuned)
        candidate.update({name: value for (name, _), value in zip(axes, combination, strict=True)})
        candidates.append(candidate)
    return candidates


def describe(candidate: dict[str, float]) -> str:
    return ", ".join(f"{k} {v:.3g}" for k, v in candidate.items())


def run(stage: str, root: pathlib.Path, config: Config, seed: int, resume: bool = False) -> dict[str, Any]:
    from barn_gym.pipeline.barn_eval import run_barn_eval, run_table
    from barn_gym.pipeline.headroom import Runs, estimate

    folder = root / "headroom"
    folder.mkdir(parents=True, exist_ok=True)
    settings, validate = config.headroom, config.validate
    candidates = (grid_candidates(root, settings.grid) if settings.grid
                  else fixed_candidates(root, settings.candidates))
    start = time.perf_counter()
    progress = bar(len(candidates), f"headroom: {len(candidates)} settings on {validate.world_set}", "setting")
    scores, successes, summaries = [], [], []
    worlds: list[str] = []
    for k, candidate in enumerate(candidates):
        report = folder / f"candidate_{k}.json"
        summary = run_barn_eval(report, config.run, validate.world_set, settings.runs, settings.jobs, seed,
                                params=list(candidate.items()), what="headroom candidate")
        worlds, table = run_table(report)
        scores.append(table["score"])
        successes.append(table["success"])
        summaries.append({k: summary[k] for k in ("success", "collision", "timeout", "time", "score")})
        progress.update(1)
    progress.close()
    headroom = estimate(Runs(np.array(scores), np.array(successes)), settings.shrinkage)

    def row(name: str, c: Any) -> dict[str, Any]:
        return {"choice": name, "score": c.score, "success": c.success,
                "paired_difference": c.paired_difference, "paired_se": c.paired_se}

    result: dict[str, Any] = {
        "world_set": validate.world_set, "runs": settings.runs, "seed": seed, "splits": headroom.splits,
        "shrinkage": headroom.shrinkage, "worlds": worlds,
        "candidates": [{"params": c, **s} for c, s in zip(candidates, summaries, strict=True)],
        "best_constant_all_runs": headroom.best_constant_index,
        "held_out": [row("best constant", headroom.best_constant), row("per-world choice", headroom.per_world),
                     row(f"per-world choice, shrunk (w = {headroom.shrinkage:g})", headroom.shrunk)],
        "in_sample_oracle": {"score": headroom.in_sample_oracle.score,
                             "success": headroom.in_sample_oracle.success},
    }
    (folder / "headroom.json").write_text(json.dumps(result, indent=2) + "\n")
    (folder / "candidates.json").write_text(json.dumps(candidates, indent=2) + "\n")
    lines = [f"Headroom on {validate.world_set} ({len(worlds)} worlds x {settings.runs} runs, {len(candidates)} "
             f"candidates, {headroom.splits} splits: chosen on half the runs, scored on the other half)", "",
             "| choice | score | success | vs the best constant (score) |", "|---|---|---|---|"]
    for r in result["held_out"]:
        lines.append(f"| {r['choice']} | {r['score']:.3f} | {r['success']:.3f} | "
                     f"{r['paired_difference']:+.3f} ± {r['paired_se']:.3f} |")
    oracle = result["in_sample_oracle"]
    lines.append(f"| per-world best, in sample (an oracle: optimistic) | {oracle['score']:.3f} | "
                 f"{oracle['success']:.3f} | |")
    lines += ["", f"Best constant on all runs: {describe(candidates[headroom.best_constant_index])}."]
    (folder / "headroom.md").write_text("\n".join(lines) + "\n")
    for k in range(len(candidates)):
        (folder / f"candidate_{k}.json").unlink(missing_ok=True)
    per_world, shrunk = headroom.per_world, headroom.shrunk
    log_line(f"headroom: on {validate.world_set}, held out, the best constant scores "
             f"{headroom.best_constant.score:.3f} (success {headroom.best_constant.success:.3f}), the per-world "
             f"choice {per_world.score:.3f} ({per_world.paired_difference:+.3f} ± {per_world.paired_se:.3f}), shrunk "
             f"{shrunk.score:.3f} ({shrunk.paired_difference:+.3f} ± {shrunk.paired_se:.3f})")
    return finish(folder, {"stage": "headroom", "seconds": time.perf_counter() - start,
                           "evaluations": len(candidates), **{k: result[k] for k in
                                                              ("world_set", "held_out", "in_sample_oracle")}})
