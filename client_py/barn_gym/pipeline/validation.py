"""Validation of a TD3 stage while it trains: the whole stack, with the stage's current actor
frozen in the engine, through barn-eval on held-out training worlds (barn:val by default;
never the test set), every `validate_every` env steps and once at the end. The learning
curve of success, time and score comes out of it, and the stage keeps the checkpoint with
the best validation score (BARN's metric) when `select` is best.

Every validation of a stage uses the same seed, so that checkpoints are compared on the same
laser-noise draws of the same worlds."""

from __future__ import annotations

import csv
import pathlib
import tempfile
from typing import Any

from barn_gym.pipeline.barn_eval import run_barn_eval
from barn_gym.pipeline.config import RunSettings, ValidateSettings

FIELDS = ("env_steps", "success", "collision", "timeout", "time", "score", "tracking_error",
          "tracking_error_true", "wall_seconds")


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
        self.history: list[dict[str, float]] = []

    def __call__(self, policy: bytes, env_steps: int) -> dict[str, float]:
        with tempfile.TemporaryDirectory(prefix=f"barn-validate-{self.stage}-") as scratch:
            path = pathlib.Path(scratch) / "policy.msgpack"
            path.write_bytes(policy)
            policies = {**self.frozen, self.role: path}
            summary = run_barn_eval(pathlib.Path(scratch) / "report.json", self.run, self.settings.world_set,
                                    self.settings.runs, self.settings.jobs, self.seed,
                                    tuning=policies.get("tuning"), compensation=policies.get("compensation"),
                                    what=f"{self.stage} validation")
        row = {"env_steps": float(env_steps), **{k: summary[k] for k in FIELDS if k != "env_steps"}}
        self.history.append(row)
        self.write()
        return row

    def write(self) -> None:
        with open(self.folder / "validation.csv", "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=list(FIELDS))
            writer.writeheader()
            for row in self.history:
                writer.writerow({k: (int(row[k]) if k == "env_steps" else row[k]) for k in FIELDS})


def better(candidate: dict[str, Any], best: dict[str, Any] | None) -> bool:
    """Whether a validation row beats the best so far: a higher score (success and time in
    BARN's one number), then a higher success rate, then the earlier checkpoint."""
    if best is None:
        return True
    return (candidate["score"], candidate["success"]) > (best["score"], best["success"])
