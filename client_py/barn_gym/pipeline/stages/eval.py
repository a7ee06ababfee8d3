"""The eval stage: Table I through barn-eval with the frozen policies of the TD3 stages (and
the fixed stage's setting when that stage ran) on the eval worlds. It needs the pt stage; the
rows of the rc and pt2 stages are run when those stages are done (a run that stops after pt,
as APPLR's method and the dynamic-world runs do, gets the rows it has, and is told which it
lacks)."""

from __future__ import annotations

import json
import pathlib
import time
from typing import Any

from barn_gym.pipeline.config import Config
from barn_gym.pipeline.progress import bar, log_line
from barn_gym.pipeline.stages.common import finish, need, stage_done


def oracle_of(candidates: list[dict[str, float]], folder: pathlib.Path, config: Config,
              seed: int) -> dict[str, float]:
    """Every headroom candidate on the eval worlds, and per world the best of them (an
    oracle: chosen on the runs it is scored on)."""
    from barn_gym.pipeline.barn_eval import run_barn_eval, run_table
    from barn_gym.pipeline.table1 import oracle_row

    tables = []
    for k, candidate in enumerate(candidates):
        report = folder / f"oracle_candidate_{k}.json"
        run_barn_eval(report, config.run, config.eval.world_set, config.eval.runs, config.eval.jobs, seed,
                      params=list(candidate.items()), what="barn-eval for the oracle's candidate")
        tables.append(run_table(report)[1])
    return oracle_row(tables)


def run(stage: str, root: pathlib.Path, config: Config, seed: int, resume: bool = False) -> dict[str, Any]:
    from barn_gym.pipeline.table1 import (
        combine,
        evaluate_row,
        markdown,
        paired_to_fixed,
        report_name,
        rows_for,
        write_table,
    )

    folder = root / "eval"
    folder.mkdir(parents=True, exist_ok=True)
    paths = {"pt": need(root, "pt", "policy.msgpack")}
    paths.update({name: need(root, name, "policy.msgpack") for name in ("rc", "pt2") if stage_done(root / name)})
    # The fixed row when the fixed stage ran (it is not one of the paper's).
    fixed = (json.loads(need(root, "fixed", "setting.json").read_text())["params"]
             if stage_done(root / "fixed") else None)
    # The per-world best constant when the headroom stage ran and the config asks for it.
    oracle = (json.loads(need(root, "headroom", "candidates.json").read_text())
              if stage_done(root / "headroom") and config.headroom.eval_oracle else None)
    rows_to_run = [r for r in rows_for(config.run.planner)
                   if (r[1] != "fixed" or fixed is not None) and (r[1] != "oracle" or oracle)]
    lacking = [(method, [s for s in (tuning, compensation) if s in ("rc", "pt2") and s not in paths])
               for method, tuning, compensation in rows_to_run]
    for method, missing in lacking:
        if missing:
            verb = "stages have" if len(missing) > 1 else "stage has"
            log_line(f"eval: row {method} left out: the {' and '.join(missing)} {verb} not run")
    rows_to_run = [r for r, (_, missing) in zip(rows_to_run, lacking, strict=True) if not missing]
    start = time.perf_counter()
    rows: dict[str, dict[str, float]] = {}
    progress = bar(len(rows_to_run), f"eval: Table I on {config.eval.world_set}", "row")
    for method, tuning, compensation in rows_to_run:
        progress.set_postfix(row=method)
        if tuning == "oracle":
            assert oracle is not None
            rows[method] = oracle_of(oracle, folder, config, seed)
            progress.update(1)
            continue
        rows[method] = evaluate_row(method, paths.get(tuning) if tuning else None,
                                    paths[compensation] if compensation else None,
                                    folder / report_name(method), config.run, config.eval, seed,
                                    params=fixed if tuning == "fixed" else None)
        progress.update(1)
    progress.close()
    for method, paired in paired_to_fixed(folder, list(rows)).items():
        rows[method].update(paired)
    (folder / "rows.json").write_text(json.dumps(rows, indent=2) + "\n")
    table = combine([rows], config.run, config.eval, [seed])
    write_table(table, folder)
    print(markdown(table), flush=True)
    return finish(folder, {"stage": "eval", "seconds": time.perf_counter() - start, "rows": rows})
