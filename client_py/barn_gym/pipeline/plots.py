"""PNG charts (matplotlib, Agg): a stage's learning curve and the Table I chart."""

from __future__ import annotations

import csv
import pathlib
from typing import Any

import numpy as np


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def rolling(values: list[float], window: int) -> np.ndarray:
    x = np.asarray(values, float)
    if len(x) == 0:
        return x
    window = max(1, min(window, len(x)))
    c = np.cumsum(np.insert(x, 0, 0.0))
    head = c[1:window] / np.arange(1, window)
    return np.concatenate([head, (c[window:] - c[:-window]) / window])


def write_curve(rows: list[dict[str, Any]], path: pathlib.Path) -> None:
    """A stage's finished episodes as CSV (env_steps, return, then the outcome columns)."""
    fields = sorted({k for r in rows for k in r}, key=lambda k: (k != "env_steps", k != "return", k))
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=fields or ["env_steps", "return"])
        writer.writeheader()
        writer.writerows(rows)


def learning_curve(curve_csv: pathlib.Path, png: pathlib.Path, title: str) -> None:
    """Episode return over env steps (every episode, and a rolling mean over 1 % of them,
    at least 20), beside the rolling success rate (tuning face) or collision rate (the
    compensation face's 0.1 s tracking episodes, which rarely end a navigation)."""
    with open(curve_csv) as f:
        rows = list(csv.DictReader(f))
    plt = _pyplot()
    compensation = bool(rows) and "navigation_done" in rows[0]
    outcome = "collision" if compensation else "success"
    has_outcome = bool(rows) and outcome in rows[0]
    window = max(20, len(rows) // 100)
    fig, axes = plt.subplots(1, 2 if has_outcome else 1, figsize=(10 if has_outcome else 5.5, 3.6))
    axes = np.atleast_1d(axes)
    steps = [int(r["env_steps"]) for r in rows]
    returns = [float(r["return"]) for r in rows]
    axes[0].plot(steps, returns, ".", alpha=0.15, ms=2, color="tab:blue")
    axes[0].plot(steps, rolling(returns, window), color="black", lw=1.2, label=f"mean of {window}")
    axes[0].set(xlabel="env steps", ylabel="episode return", title=f"{title}: return")
    axes[0].legend(loc="lower right", fontsize=8)
    if has_outcome:
        axes[1].plot(steps, rolling([float(r[outcome]) for r in rows], window), color="tab:green")
        axes[1].set(xlabel="env steps", ylabel=f"{outcome} (mean of {window})", ylim=(-0.02, 1.02),
                    title=f"{title}: {outcome}")
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)


def validation_curve(validation_csv: pathlib.Path, png: pathlib.Path, title: str, world_set: str) -> None:
    """The whole stack's success rate, completion time and BARN score on the validation
    worlds at each validation of a stage, the exported (best) checkpoint marked."""
    with open(validation_csv) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return
    plt = _pyplot()
    steps = [int(r["env_steps"]) for r in rows]
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.4))
    best = int(np.argmax([float(r["score"]) for r in rows]))
    for ax, key, label in ((axes[0], "success", "success rate"), (axes[1], "time", "completion time (s)"),
                           (axes[2], "score", "BARN score")):
        values = [float(r[key]) for r in rows]
        ax.plot(steps, values, "o-", ms=3, color="tab:blue")
        ax.plot([steps[best]], [values[best]], "*", ms=11, color="tab:red", label="best score")
        ax.set(xlabel="env steps", ylabel=label, title=f"{title}: {label}")
        ax.grid(alpha=0.3)
    axes[0].set_ylim(-0.02, 1.02)
    axes[2].legend(loc="lower right", fontsize=8)
    fig.suptitle(f"{title}: the whole stack on {world_set} (validation)", fontsize=10)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)


def table_chart(table: dict[str, Any], png: pathlib.Path) -> None:
    """table_figure, saved as a PNG."""
    plt = _pyplot()
    fig = table_figure(table)
    fig.savefig(png, dpi=110)
    plt.close(fig)


def table_figure(table: dict[str, Any]) -> Any:
    """Per Table I row: how its runs ended (success, collision, timeout, stacked, with the
    paper's success rate marked) and the completion time beside the paper's. Error bars (±1
    std over the seeds) only when there are several seeds; the legends sit below the axes,
    clear of the bars."""
    plt = _pyplot()
    rows = table["rows"]
    names = [r["method"] for r in rows]
    x = np.arange(len(rows))
    several = table["seeds_count"] > 1

    def measured(key: str, scale: float) -> tuple[list[float], list[float] | None]:
        mean = [r["measured"][key]["mean"] * scale for r in rows]
        std = [r["measured"][key]["std"] * scale for r in rows]
        return mean, (std if several else None)

    fig, axes = plt.subplots(1, 2, figsize=(10, 4.4))
    bottom = np.zeros(len(rows))
    for key, color in (("success", "tab:green"), ("collision", "tab:red"), ("timeout", "tab:orange")):
        mean, std = measured(key, 100.0)
        axes[0].bar(x, mean, 0.6, bottom=bottom, yerr=std, capsize=3, color=color, label=f"{key} (measured)")
        bottom += np.asarray(mean)
    paper_success = [r["paper"]["success"] if r["paper"] else np.nan for r in rows]  # none for Fixed+FC
    axes[0].plot(x, paper_success, "kD", markersize=6, label="paper's success (Gazebo)")
    axes[0].set(ylabel="runs (%)", ylim=(0, 105))
    mean, std = measured("time", 1.0)
    axes[1].bar(x - 0.2, mean, 0.4, yerr=std, capsize=3, label="barn-gym (measured)", color="tab:blue")
    axes[1].bar(x + 0.2, [r["paper"]["time"] if r["paper"] else np.nan for r in rows], 0.4,
                label="paper (Gazebo)", color="tab:gray")
    axes[1].set(ylabel="completion time of successful runs (s)")
    for ax in axes:
        ax.set_xticks(x, names)
        ax.grid(axis="y", alpha=0.3)
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=2, fontsize=8, frameon=False)
    spread = "mean ± std over the seeds" if several else "one seed: no spread"
    fig.suptitle(f"Table I on {table['world_set']} ({table['profile']} profile, {table['seeds_count']} "
                 f"seed(s), {spread})")
    fig.tight_layout()
    return fig
