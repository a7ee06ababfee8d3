"""barn_gym.pipeline.validation: a checkpoint's validation run, the curve it writes, and the
rule that picks the best."""

import csv
import json
import pathlib

import pytest

from barn_gym.pipeline import validation
from barn_gym.pipeline.config import RunSettings, ValidateSettings


def test_a_better_checkpoint_has_the_higher_score_then_success():
    assert validation.better({"score": 0.3, "success": 0.5}, None)
    assert validation.better({"score": 0.31, "success": 0.5}, {"score": 0.3, "success": 0.9})
    assert validation.better({"score": 0.3, "success": 0.6}, {"score": 0.3, "success": 0.5})
    assert not validation.better({"score": 0.3, "success": 0.5}, {"score": 0.3, "success": 0.5})  # the earlier


def test_each_validation_runs_the_stack_with_the_candidate_and_writes_the_curve(tmp_path, monkeypatch):
    calls = []

    def fake_barn_eval(out, run, world_set, runs, jobs, seed, tuning=None, compensation=None, what=""):
        calls.append({"world_set": world_set, "runs": runs, "seed": seed,
                      "tuning": pathlib.Path(tuning).read_bytes() if tuning else None, "compensation": compensation})
        # Two worlds x three runs; every later validation gains 0.1 in one run.
        scores = [[0.3, 0.0, 0.3], [0.3, 0.3, 0.0]]
        scores[0][1] += 0.1 * (len(calls) - 1)
        out.write_text(json.dumps({"worlds": [{"world": f"w{w}", "runs": [
            {"success": s > 0, "collision": False, "timeout": s == 0, "score": s, "time": 9.0} for s in row]}
            for w, row in enumerate(scores)]}))
        return {"success": 0.5 + 0.1 * len(calls), "collision": 0.0, "timeout": 0.5, "time": 9.0, "score": 0.3,
                "tracking_error": 0.02, "tracking_error_true": 0.01, "wall_seconds": 1.0}

    monkeypatch.setattr(validation, "run_barn_eval", fake_barn_eval)
    frozen = tmp_path / "rc.msgpack"
    validator = validation.Validator("pt2", "tuning", RunSettings(), ValidateSettings(runs=3), 5,
                                     {"compensation": frozen}, tmp_path)
    row = validator(b"policy-bytes", 1000)
    validator(b"policy-bytes", 2000)
    assert row["env_steps"] == 1000 and row["success"] == pytest.approx(0.6)
    assert row["score_vs_start"] == 0.0 and not row["beats_start"]  # the first validation is the start
    assert calls[0] == {"world_set": "barn:val", "runs": 3, "seed": 5, "tuning": b"policy-bytes",
                        "compensation": frozen}
    rows = list(csv.DictReader((tmp_path / "validation.csv").open()))
    assert [r["env_steps"] for r in rows] == ["1000", "2000"]
    # One run of six 0.1 better: a mean lead of 0.1 / 6 with a standard error as large.
    assert float(rows[1]["score_vs_start"]) == pytest.approx(0.1 / 6)
    assert float(rows[1]["score_vs_start_se"]) == pytest.approx(0.1 / 6)
    assert rows[1]["beats_start"] == "0.0"
    with pytest.raises(ValueError, match="role"):
        validation.Validator("pt", "planner", RunSettings(), ValidateSettings(), 0, {}, tmp_path)


def test_a_checkpoint_beats_the_start_by_two_standard_errors_of_the_paired_difference():
    start = [0.3, 0.0, 0.3, 0.3] * 10
    assert validation.paired_difference(start, start) == (0.0, 0.0)
    better = [s + 0.05 for s in start]  # the same lead in every run: no spread
    difference, se = validation.paired_difference(better, start)
    assert difference == pytest.approx(0.05) and se == pytest.approx(0.0, abs=1e-12)
    assert validation.beats(difference, se)
    noisy = [s + (0.3 if i % 2 else -0.28) for i, s in enumerate(start)]  # +0.01 on average, +-0.3 a run
    assert not validation.beats(*validation.paired_difference(noisy, start))
    assert not validation.beats(-0.1, 0.0)
    with pytest.raises(ValueError, match="differ in number"):
        validation.paired_difference([0.1], [0.1, 0.2])
