"""The fixed stage: the best constant setting of the tuned parameters, searched with CMA-ES on
training worlds through barn-eval, its finalists re-run on the validation worlds; the floor a
learned tuner must beat -> setting.json (barn_gym.pipeline.fixed: the search)."""

from __future__ import annotations

import json
import pathlib
import time
from typing import Any

import numpy as np

from barn_gym.actions import action_for, parameter_values
from barn_gym.pipeline.config import Config, RunSettings
from barn_gym.pipeline.envs import TUNING_ID, TUNING_POLICY_KEYS, face_config, make_env
from barn_gym.pipeline.progress import bar, log_line
from barn_gym.pipeline.stages.common import finish

# The seed of the fixed setting's second validation, on fresh runs: the finalists' own runs
# chose it, so their best figure is optimistic.
FRESH_SEED_OFFSET = 1_000_003


def tuned_ranges(run: RunSettings) -> tuple[list[str], list[float], list[float], list[float], list[bool]]:
    """The tuning face's tuned parameters, their ranges, the untuned stack's values (from
    the server's spec and a reset of the face) and which take whole values (rounded, as the
    face rounds them), so that the search covers the box the tuner's actions cover."""
    from barn_gym.pipeline.tools import whole_parameters

    venv = make_env(TUNING_ID, 1, run, None, world_set="default")
    try:
        fc = face_config(venv, TUNING_POLICY_KEYS)
        venv.reset()
        defaults = [float(v) for v in venv.reset_infos[0]["params"]]
    finally:
        venv.close()
    whole = whole_parameters(run.planner)
    names = list(fc["tuned_params"])
    return names, list(fc["param_low"]), list(fc["param_high"]), defaults, [n in whole for n in names]


def run(stage: str, root: pathlib.Path, config: Config, seed: int, resume: bool = False) -> dict[str, Any]:
    from barn_gym.pipeline.barn_eval import run_barn_eval
    from barn_gym.pipeline.fixed import cma_es, write_search
    from barn_gym.pipeline.validation import better

    folder = root / "fixed"
    folder.mkdir(parents=True, exist_ok=True)
    run_settings, settings, validate = config.run, config.fixed, config.validate
    start = time.perf_counter()
    names, low, high, defaults, whole = tuned_ranges(run_settings)
    total = settings.population * settings.generations
    progress = bar(total + settings.finalists, f"fixed: CMA-ES on {settings.world_set}", "setting")
    best_score = -1.0

    def evaluate(x: np.ndarray, generation: int) -> tuple[float, dict[str, float]]:
        nonlocal best_score
        params = list(zip(names, parameter_values(x, low, high, whole), strict=True))
        summary = run_barn_eval(folder / "candidate.json", run_settings, settings.world_set, settings.runs,
                                settings.jobs, seed, params=params, what="fixed-stage candidate")
        best_score = max(best_score, summary["score"])
        progress.update(1)
        progress.set_postfix(best=f"{best_score:.3f}")
        return summary["score"], {k: summary[k] for k in ("success", "collision", "timeout", "time")}

    start_action = action_for(defaults, low, high)
    candidates = cma_es(evaluate, start_action, settings.sigma, settings.population, settings.generations, seed)
    write_search(candidates, names, low, high, folder / "search.csv", whole)
    # The candidates' exact settings (the CSV rounds them), for the headroom stage.
    (folder / "search.json").write_text(json.dumps(
        [{"params": dict(zip(names, parameter_values(c.x, low, high, whole), strict=True)), "fitness": c.fitness}
         for c in candidates], indent=2) + "\n")
    # The finalists on the validation worlds (fewer chances to pick a lucky candidate).
    ranked = sorted(candidates, key=lambda c: -c.fitness)[:settings.finalists]
    finalists = []
    chosen: dict[str, Any] | None = None
    for c in ranked:
        params = list(zip(names, parameter_values(c.x, low, high, whole), strict=True))
        summary = run_barn_eval(folder / "finalist.json", run_settings, validate.world_set, validate.runs,
                                validate.jobs, seed, params=params, what="fixed-stage finalist")
        progress.update(1)
        row: dict[str, Any] = {"params": dict(params), "action": [float(a) for a in c.x],
                               "search_score": c.fitness,
                               **{k: summary[k] for k in ("success", "collision", "timeout", "time", "score")}}
        finalists.append(row)
        if better(row, chosen):
            chosen = row
    progress.close()
    for scratch in ("candidate.json", "finalist.json"):
        (folder / scratch).unlink(missing_ok=True)
    assert chosen is not None
    fresh = run_barn_eval(folder / "fresh.json", run_settings, validate.world_set, validate.runs, validate.jobs,
                          seed + FRESH_SEED_OFFSET, params=list(chosen["params"].items()),
                          what="the fixed setting on fresh runs")
    (folder / "fresh.json").unlink(missing_ok=True)
    setting = {"params": chosen["params"], "action": chosen["action"], "search_world_set": settings.world_set,
               "validation_world_set": validate.world_set, "validation": {k: chosen[k] for k in
                                                                         ("success", "time", "score")},
               "validation_fresh": {k: fresh[k] for k in ("success", "collision", "timeout", "time", "score")},
               "defaults": dict(zip(names, defaults, strict=True)), "finalists": finalists,
               "evaluations": len(candidates)}
    (folder / "setting.json").write_text(json.dumps(setting, indent=2) + "\n")
    described = ", ".join(f"{k} {v:.3g}" for k, v in chosen["params"].items())
    log_line(f"fixed: {len(candidates)} settings on {settings.world_set} x {settings.runs}; the best "
             f"(on {validate.world_set}: success {chosen['success']:.3f}, time {chosen['time']:.1f} s, "
             f"score {chosen['score']:.3f}; on fresh runs {fresh['success']:.3f}, {fresh['time']:.1f} s, "
             f"{fresh['score']:.3f}): {described}")
    return finish(folder, {"stage": "fixed", "seconds": time.perf_counter() - start, **setting,
                           "evaluations": len(candidates) + len(finalists)})
