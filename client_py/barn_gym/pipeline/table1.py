"""Table I: the rows of the paper's alternating-training table, each a headless barn-eval
over the eval world set, beside the paper's figures, and the best constant setting of the
fixed stage (the floor a learned tuner must beat; not in the paper); written as markdown,
JSON and a PNG chart. Several seeds: every cell as mean ± std over them.

The rows: TEB+FC the untuned stack (TEB, 10 Hz feedforward controller; DWA+FC with
run.planner = dwa, whose command the same controller passes on, and then no paper figures
beside: the paper tunes TEB); Fixed+FC the fixed
stage's constant setting under it; Oracle+FC, when the headroom stage ran, the per-world best
of its candidate constants, chosen on the eval runs themselves (an oracle, optimistic by
construction: the bar above what a constant can give); PT+FC the learned 1 Hz parameter tuner over it; PT+RC
the tuner with the learned 50 Hz feedback controller (RC) under the planner; 2PT+RC the
tuner trained again with the RC in the loop.

Every row that ran on the same worlds and seeds as Fixed+FC also carries its paired difference
to it (score and success, run by run, with the standard error of the mean difference): the
rows' runs meet the same laser noise, so the pairs cancel most of the noise that separates
two unpaired means."""

from __future__ import annotations

import json
import pathlib
from typing import Any

import numpy as np

from barn_gym.pipeline.barn_eval import run_barn_eval
from barn_gym.pipeline.config import EvalSettings, RunSettings

# Table I of the seed paper (success rate %, completion time s), BARN test set in Gazebo.
PAPER = {"TEB+FC": (70.0, 26.7), "PT+FC": (84.0, 13.2), "PT+RC": (90.0, 12.9), "2PT+RC": (98.0, 10.2)}
# Which frozen policies each row runs (stage whose policy.msgpack it is); "fixed" runs the
# fixed stage's setting (its params) instead of a tuner.
ROWS = (("TEB+FC", None, None), ("Fixed+FC", "fixed", None), ("Oracle+FC", "oracle", None),
        ("PT+FC", "pt", None), ("PT+RC", "pt", "rc"), ("2PT+RC", "pt2", "rc"))


def rows_for(planner: str) -> tuple[tuple[str, str | None, str | None], ...]:
    """Table I's rows for a run's planner: the untuned row is named after it."""
    return ((f"{planner.upper()}+FC", None, None),) + ROWS[1:]
METRICS = ("success", "collision", "timeout", "time", "score", "tracking_error", "tracking_error_true",
           "score_vs_fixed", "score_vs_fixed_se", "success_vs_fixed", "success_vs_fixed_se")


def report_name(method: str) -> str:
    """The file name of a row's barn-eval report in the eval folder."""
    return f"{method.replace('+', '_')}.json"


def paired_to_fixed(folder: pathlib.Path, methods: list[str]) -> dict[str, dict[str, float]]:
    """Each row's paired difference to Fixed+FC (run by run on the same worlds and seeds) in
    score and success, with the standard errors; the rows without a report of their own
    (the oracle) or without Fixed+FC are left out."""
    from barn_gym.pipeline.barn_eval import run_table
    from barn_gym.pipeline.validation import paired_difference

    fixed = folder / report_name("Fixed+FC")
    if not fixed.is_file():
        return {}
    fixed_worlds, fixed_table = run_table(fixed)
    out: dict[str, dict[str, float]] = {}
    for method in methods:
        report = folder / report_name(method)
        if method == "Oracle+FC" or not report.is_file():
            continue
        worlds, table = run_table(report)
        if worlds != fixed_worlds or table["score"].shape != fixed_table["score"].shape:
            raise ValueError(f"{report} and {fixed} did not run the same worlds and runs")
        row: dict[str, float] = {}
        for metric in ("score", "success"):
            d, se = paired_difference(table[metric].ravel().tolist(), fixed_table[metric].ravel().tolist())
            row[f"{metric}_vs_fixed"], row[f"{metric}_vs_fixed_se"] = d, se
        out[method] = row
    return out


def evaluate_row(method: str, tuning: pathlib.Path | None, compensation: pathlib.Path | None,
                 out: pathlib.Path, run: RunSettings, settings: EvalSettings, seed: int,
                 params: dict[str, float] | None = None) -> dict[str, Any]:
    return run_barn_eval(out, run, settings.world_set, settings.runs, settings.jobs, seed,
                         tuning=tuning, compensation=compensation, params=list((params or {}).items()),
                         what=f"barn-eval for {method}")


def oracle_row(tables: list[dict[str, Any]]) -> dict[str, float]:
    """The per-world best of several settings' runs (each a run_table of the same worlds and
    runs): in each world the setting with the best mean score, its means there, averaged over
    the worlds as barn-eval averages (time over the worlds with a success)."""
    scores = np.array([t["score"].mean(axis=1) for t in tables])  # setting x world
    best = np.argmax(scores, axis=0)
    worlds = np.arange(scores.shape[1])
    row: dict[str, float] = {}
    for metric in ("success", "collision", "timeout", "score"):
        row[metric] = float(np.array([t[metric].mean(axis=1) for t in tables])[best, worlds].mean())
    times = np.array([t["time"] for t in tables])[best, worlds]  # world x run, NaN where failed
    per_world = [float(np.nanmean(w)) for w in times if not np.isnan(w).all()]
    row["time"] = float(np.mean(per_world)) if per_world else float("nan")
    row["tracking_error"] = row["tracking_error_true"] = float("nan")
    return row


def combine(per_seed: list[dict[str, dict[str, float]]], run: RunSettings, settings: EvalSettings,
            seeds: list[int]) -> dict[str, Any]:
    """Rows of mean and std (population, over seeds) of every metric."""
    rows = []
    for method, _, _ in rows_for(run.planner):
        if not all(method in s for s in per_seed):
            continue  # a row some seed did not evaluate (e.g. without the fixed stage)
        measured = {}
        for metric in METRICS:
            values = np.array([s[method].get(metric, np.nan) for s in per_seed], float)
            measured[metric] = {"mean": float(values.mean()), "std": float(values.std()),
                                "per_seed": values.tolist()}
        paper = PAPER.get(method) if run.planner == "teb" else None  # the paper's figures are TEB's
        rows.append({"method": method, "measured": measured,
                     "paper": {"success": paper[0], "time": paper[1]} if paper else None})
    return {"world_set": settings.world_set, "runs": settings.runs, "profile": run.profile,
            "planner": run.planner, "seeds": seeds, "seeds_count": len(seeds), "rows": rows}


def markdown(table: dict[str, Any]) -> str:
    def cell(m: dict[str, Any], scale: float = 1.0, digits: int = 1) -> str:
        if len(m["per_seed"]) > 1:
            return f"{m['mean'] * scale:.{digits}f} ± {m['std'] * scale:.{digits}f}"
        return f"{m['mean'] * scale:.{digits}f}"
    lines = [
        f"Table I on {table['world_set']} ({table['runs']} runs per world, profile {table['profile']}, "
        f"planner {table['planner']}, seeds {', '.join(map(str, table['seeds']))}); paper: Gazebo, BARN test set.",
        "",
        "| Method | Success (%) | Collision (%) | Timeout (%) | Time (s) | Score | Score vs Fixed+FC (paired) "
        "| Tracking error (m) | Tracking error, true pose (m) | Paper success (%) | Paper time (s) |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]

    def paired(m: dict[str, Any]) -> str:
        d, se = m["score_vs_fixed"], m["score_vs_fixed_se"]
        if np.isnan(d["mean"]):
            return ""
        if len(d["per_seed"]) > 1:
            # Over seeds: the mean difference ± its std over the seeds, and the standard error
            # of that mean from each seed's own (the seeds' runs are independent).
            pooled = float(np.sqrt(np.sum(np.square(se["per_seed"])))) / len(se["per_seed"])
            return f"{d['mean']:+.3f} ± {d['std']:.3f} (SE {pooled:.3f})"
        return f"{d['mean']:+.3f} (SE {se['mean']:.3f})"
    for row in table["rows"]:
        m = row["measured"]
        paper = (f"{row['paper']['success']:.0f} | {row['paper']['time']:.1f}" if row["paper"]
                 else "(the paper tunes TEB) | " if table["planner"] != "teb"
                 else "(an oracle, not in the paper) | " if row["method"] == "Oracle+FC" else "(not in the paper) | ")
        lines.append(f"| {row['method']} | {cell(m['success'], 100)} | {cell(m['collision'], 100)} | "
                     f"{cell(m['timeout'], 100)} | {cell(m['time'])} | {cell(m['score'], 1, 3)} | {paired(m)} | "
                     f"{cell(m['tracking_error'], 1, 4)} | {cell(m['tracking_error_true'], 1, 4)} | {paper} |")
    return "\n".join(lines) + "\n"


def write_table(table: dict[str, Any], folder: pathlib.Path) -> None:
    from barn_gym.pipeline.plots import table_chart

    (folder / "table1.json").write_text(json.dumps(table, indent=2) + "\n")
    (folder / "table1.md").write_text(markdown(table))
    table_chart(table, folder / "table1.png")
