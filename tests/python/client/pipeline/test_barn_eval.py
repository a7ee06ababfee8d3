"""barn_gym.pipeline.barn_eval: the command a run's settings give, the summary read back, a
failure named."""

import json
import pathlib
import subprocess

import pytest

from barn_gym.pipeline import barn_eval
from barn_gym.pipeline.config import RunSettings


def test_the_command_carries_the_runs_settings_and_the_summary_comes_back(tmp_path, monkeypatch):
    seen = {}

    def fake_run(command, capture_output, text):
        seen["command"] = command
        out = pathlib.Path(command[command.index("--out") + 1])
        out.write_text(json.dumps({"summary": {"success": 0.5, "time": None, "score": 0.2}}))
        return subprocess.CompletedProcess(command, 0, "", "")

    monkeypatch.setattr(barn_eval, "find_tool", lambda name: pathlib.Path("/x") / name)
    monkeypatch.setattr(barn_eval.subprocess, "run", fake_run)
    run = RunSettings(profile="ideal", laser_noise=False, data_dir="/data/barn")
    summary = barn_eval.run_barn_eval(tmp_path / "r.json", run, "barn:val", 2, 3, 9,
                                      tuning=tmp_path / "pt.msgpack", params=[("max_vel_x", 1.5)])
    command = seen["command"]
    assert command[:9] == ["/x/barn-eval", "--worlds", "barn:val", "--runs", "2", "--jobs", "3", "--profile",
                           "ideal"]
    assert "--no-noise" in command and command[command.index("--data") + 1] == "/data/barn"
    assert command[command.index("--tuning-policy") + 1] == str(tmp_path / "pt.msgpack")
    assert "--compensation-policy" not in command
    assert command[command.index("--param") + 1] == "max_vel_x=1.5"
    assert summary["success"] == 0.5 and summary["score"] == 0.2
    assert summary["time"] != summary["time"]  # no successful run: NaN
    assert summary["collision"] != summary["collision"]  # a key the report lacks: NaN


def test_a_failed_barn_eval_is_named(tmp_path, monkeypatch):
    monkeypatch.setattr(barn_eval, "find_tool", lambda name: pathlib.Path("/x") / name)
    monkeypatch.setattr(barn_eval.subprocess, "run",
                        lambda command, capture_output, text: subprocess.CompletedProcess(command, 2, "", "bad world"))
    with pytest.raises(barn_eval.EvaluationFailed, match="fixed-stage candidate failed: bad world"):
        barn_eval.run_barn_eval(tmp_path / "r.json", RunSettings(), "barn:x", 1, 1, 0, what="fixed-stage candidate")
