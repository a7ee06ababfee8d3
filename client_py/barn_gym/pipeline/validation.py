"""Validation of a TD3 stage while it trains: the whole stack, with the stage's current actor
frozen in the engine, through barn-eval on held-out training worlds (barn:val by default;
never the test set), every `validate_every` env steps and once at the end. The learning
curve of success, time and score comes out of it.

Every validation of a stage uses the same seed, so that checkpoints are compared on the same
laser-noise draws of the same worlds and their differences pair up run by run. The first
validation is the stage's start (before its first gradient step); with `select` best, a later
checkpoint replaces the start only when it beats it by at least two standard errors of the
paired difference of the runs' scores (BARN's metric), and among those that do the highest
score is kept. Near-identical policies differ by several points on a validation of a hundred
runs, and the best of ten such validations is optimistic; the paired rule keeps a checkpoint
only when its lead is unlikely to be that noise."""

from __future__ import annotations

import csv
import math
import pathlib
import tempfile
from typing import Any

import numpy as np

from barn_gym.pipeline.barn_eval import run_barn_eval, run_table
from barn_gym.pipeline.config import RunSettings, ValidateSettings

FIELDS = ("env_steps", "success", "collision", "timeout", "time", "score", "tracking_error",
          "tracking_error_true", "wall_seconds", "score_vs_start", "score_vs_start_se", "beats_start")
# The lead over the start a checkpoint needs, in standard errors of the paired difference.
PAIRED_STANDARD_ERRORS = 2.0


class Validator:
    """Runs the stack with a candidate policy of `role` ("tuning" or "compensation") beside
    the frozen policies of the other role, if any."""

    def __init__(self, stage: str, role: str, run: RunSettings, settings: ValidateSettings, seed: int,
                 frozen: dict[str, pathlib.Path], folder: pathlib.Path) -> None:
        if role not in ("tuning", "compensation"):
            raise ValueError(f"role must be tuning or compensation, got {role!r}")
        self.stage, self.role, self.run, self.settings, self.seed = stage, role, run, settings, seed
        self.frozen = dict(frozen)
        self.folder = folder
        self.history: list[dict[str, Any]] = []
        self.start_scores: list[float] | None = None  # the first validation's runs, in order

    def __call__(self, policy: bytes, env_steps: int) -> dict[str, Any]:
        with tempfile.TemporaryDirectory(prefix=f"barn-validate-{self.stage}-") as scratch:
            path = pathlib.Path(scratch) / "policy.msgpack"
            path.write_bytes(policy)
            policies = {**self.frozen, self.role: path}
            report = pathlib.Path(scratch) / "report.json"
            summary = run_barn_eval(report, self.run, self.settings.world_set, self.settings.runs,
                                    self.settings.jobs, self.seed, tuning=policies.get("tuning"),
                                    compensation=policies.get("compensation"), what=f"{self.stage} validation")
            scores = [float(s) for s in run_table(report)[1]["score"].ravel()]
        if self.start_scores is None:
            self.start_scores = scores
        difference, se = paired_difference(scores, self.start_scores)
        row: dict[str, Any] = {"env_steps": float(env_steps),
                               **{k: summary[k] for k in FIELDS if k in summary}, "score_vs_start": difference,
                               "score_vs_start_se": se, "beats_start": float(beats(difference, se))}
        self.history.append(row)
        self.write()
        return row

    def write(self) -> None:
        with open(self.folder / "validation.csv", "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=list(FIELDS))
            writer.writeheader()
            for row in self.history:
                writer.writerow({k: (int(row[k]) if k == "env_steps" else row[k]) for k in FIELDS})


def paired_difference(scores: list[float], start: list[float]) -> tuple[float, float]:
    """The mean and the standard error of the run-by-run score difference to the start (the
    same worlds and seeds); (0, 0) for the start itself."""
    if len(scores) != len(start):
        raise ValueError(f"paired runs differ in number: {len(scores)} against {len(start)}")
    difference = np.asarray(scores, np.float64) - np.asarray(start, np.float64)
    if len(difference) < 2:
        return float(difference.mean()) if len(difference) else 0.0, 0.0
    return float(difference.mean()), float(difference.std(ddof=1) / math.sqrt(len(difference)))


def beats(difference: float, se: float) -> bool:
    """Whether a paired lead over the start is at least PAIRED_STANDARD_ERRORS of its error."""
    return difference > 0 and difference >= PAIRED_STANDARD_ERRORS * se


def better(candidate: dict[str, Any], best: dict[str, Any] | None) -> bool:
    """Whether a validation row beats the best so far: a higher score (success and time in
    BARN's one number), then a higher success rate, then the earlier checkpoint."""
    if best is None:
        return True
    return (candidate["score"], candidate["success"]) > (best["score"], best["success"])
