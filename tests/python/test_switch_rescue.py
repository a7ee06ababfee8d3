"""benchmarks/switch_rescue.py: replays of the tuning face are exact, the failure's start is
found where its stuck loop began, and the command runs end to end and refuses bad input."""

import importlib.util
import json
import os
import subprocess
import sys

import gymnasium as gym
import pytest
from barn_paths import REPO, build_dir

import barn_gym  # noqa: F401  (registers the faces)

SCRIPT = REPO / "benchmarks" / "switch_rescue.py"
os.environ.setdefault("BARN_SERVER", str(build_dir() / "bin" / "barn-server"))

spec = importlib.util.spec_from_file_location("switch_rescue", SCRIPT)
switch_rescue = importlib.util.module_from_spec(spec)
sys.modules["switch_rescue"] = switch_rescue  # (its dataclasses look their module up)
spec.loader.exec_module(switch_rescue)
Job, Result, loop_start = switch_rescue.Job, switch_rescue.Result, switch_rescue.loop_start

FAST = (0.4, 0.2, -0.5, 1.0)
SLOW = (-0.8, 0.0, 0.0, 0.6)


def result(stuck_for, collision=False):
    outcome = {"success": False, "collision": collision, "timeout": not collision, "time": 100.0, "score": 0.0}
    return Result(Job(0, 0, FAST, FAST, 0), outcome, list(stuck_for))


def test_the_failure_begins_where_its_last_span_of_infeasible_plans_began():
    # The last step reads the span as it stood at the run's end (0 in the older faces).
    assert loop_start(result([0, 0, 0.4, 1.4, 0, 0.2, 1.2, 2.2, 0])) == 5
    assert loop_start(result([0.3, 1.3, 2.3, 0])) == 0
    assert loop_start(result([0, 0.5, 0, 0, 0])) == 4       # no loop at the end: the last step
    assert loop_start(result([0, 0.5, 1.5, 0], collision=True)) == 3
    assert switch_rescue.ends_in_loop(result([0, 0.5, 0])) and not switch_rescue.ends_in_loop(result([0.5, 0, 0]))


def test_a_job_switches_at_its_step():
    job = Job(0, 0, FAST, SLOW, 3)
    assert [job.action(s) for s in (0, 2, 3, 9)] == [FAST, FAST, SLOW, SLOW]


@pytest.fixture(scope="module")
def runner():
    venv = gym.make_vec("barn_gym/Tuning-v0", num_envs=2, world_set="default", server_workers=1)
    yield switch_rescue.EpisodeRunner(venv)
    venv.close()


def test_a_replay_is_the_run_until_its_switch_and_jobs_are_independent_of_the_envs(runner):
    base = [Job(w, 100 + w, FAST, FAST, 0) for w in (3, 7, 11)]
    first = runner.run(base)
    assert [r.outcome["world"] for r in first] == ["gen:0:3", "gen:0:7", "gen:0:11"]
    # The same switched to itself, in another order, queued behind other jobs: the same runs.
    same = [Job(j.world_index, j.seed, FAST, FAST, 2) for j in base][::-1]
    switched = [Job(j.world_index, j.seed, FAST, SLOW, 2) for j in base]
    again = runner.run([*same, *switched])
    for a, b in zip(first, again[:3][::-1], strict=True):
        assert a.outcome == b.outcome and a.stuck_for == b.stuck_for
    # Switched to a slower setting after 2 s: the run takes longer.
    for a, b in zip(first, again[3:], strict=True):
        assert a.outcome["world"] == b.outcome["world"] and b.outcome["time"] > a.outcome["time"]


def run_script(tmp_path, *args):
    return subprocess.run([sys.executable, str(SCRIPT), *args], capture_output=True, text=True, cwd=tmp_path,
                          timeout=600, check=False)


def test_the_command_replays_every_failure_and_writes_its_table(tmp_path):
    # A setting that times out on the default worlds (barn-eval: on all 12 of gen:0:0..11).
    failing = {"max_vel_x": 2.0, "max_vel_theta": 3.14, "weight_obstacle": 1.0, "inflation_radius": 0.1}
    (tmp_path / "setting.json").write_text(json.dumps({"params": failing}))
    default = {"max_vel_x": 0.5, "max_vel_theta": 1.8, "weight_obstacle": 30.0, "inflation_radius": 0.5}
    (tmp_path / "candidates.json").write_text(json.dumps([failing, default]))
    done = run_script(tmp_path, "--setting", "setting.json", "--candidates", "candidates.json",
                      "--worlds", "gen:0:2", "--runs", "1", "--offsets", "1", "--envs", "2", "--workers", "1",
                      "--out", "table.md", "--json", "episodes.json")
    assert done.returncode == 0, done.stderr
    table = (tmp_path / "table.md").read_text()
    assert "the constant: success 0.000 (2 runs), 2 failures" in table
    assert "1 candidates" in table and "1 controls" in table  # the constant itself is no candidate
    record = json.loads((tmp_path / "episodes.json").read_text())
    assert len(record["base"]) == 2
    # Per failure: the switch at the start and 1 s before its failure began (where that is
    # after the first step), one candidate and one control each.
    expected = []
    for f, base in enumerate(record["base"]):
        begin = loop_start(result(base["stuck_for"], base["collision"]))
        for offset, step in (("start", 0), ("1 s", begin - 1)):
            if offset == "start" or step > 0:
                expected += [(f, offset, step, label) for label in ("candidate 0", "control 0")]
    assert sorted((r["failure"], r["offset"], r["switch_step"], r["label"]) for r in record["replays"]) == \
        sorted(expected)
    assert any(offset == "1 s" for _, offset, _, _ in expected)
    # Pooling one record gives its own summary back.
    for row, pooled in zip(record["summary"], switch_rescue.pooled([record]), strict=True):
        assert row["offset"] == pooled["offset"] and row["failures"] == pooled["failures"]
        for key in ("candidates", "control", "difference"):
            assert row[key] == pytest.approx(list(pooled[key]), nan_ok=True)
    done = run_script(tmp_path, "--pool", "episodes.json", "episodes.json", "--out", "pooled.md")
    assert done.returncode == 0, done.stderr
    assert "4 failures in 4 runs of 2 records" in (tmp_path / "pooled.md").read_text()


def test_the_extremes_are_the_constant_with_one_parameter_at_an_end(tmp_path):
    # Every parameter of this setting is at one end of its range: its other end is the only
    # extreme that differs from it.
    failing = {"max_vel_x": 2.0, "max_vel_theta": 3.14, "weight_obstacle": 1.0, "inflation_radius": 0.1}
    (tmp_path / "setting.json").write_text(json.dumps({"params": failing}))
    done = run_script(tmp_path, "--setting", "setting.json", "--extremes", "--worlds", "gen:0:1", "--runs", "1",
                      "--offsets", "1", "--controls", "1", "--envs", "2", "--workers", "1", "--json", "episodes.json")
    assert done.returncode == 0, done.stderr
    record = json.loads((tmp_path / "episodes.json").read_text())
    assert sorted(map(tuple, record["candidates"])) == sorted([(-1.0, 1.0, -1.0, -1.0), (1.0, -1.0, -1.0, -1.0),
                                                               (1.0, 1.0, 1.0, -1.0), (1.0, 1.0, -1.0, 1.0)])


@pytest.mark.parametrize(("args", "message"), [
    (["--setting", "s.json"], "no candidates: give --candidates, --extremes or both"),
    (["--candidates", "c.json"], "--setting is required (or --pool)"),
    (["--pool", "c.json"], "--pool c.json: not a --json record of this script"),
    (["--pool", "missing.json"], "--pool missing.json: not a --json record of this script"),
    (["--setting", "missing.json", "--candidates", "c.json"], "reading --setting / --candidates"),
    (["--setting", "s.json", "--candidates", "s.json"], "candidates.json must be a list"),
    (["--setting", "s.json", "--candidates", "c.json", "--offsets", "1,x"], "--offsets must be whole seconds"),
    (["--setting", "s.json", "--candidates", "c.json", "--offsets", "0"], "--offsets must be at least 1 s"),
    (["--setting", "s.json", "--candidates", "c.json", "--epsilon", "0.5"], "--epsilon must be in"),
    (["--setting", "s.json", "--candidates", "c.json", "--worlds", "nope"], "nope"),
])
def test_bad_input_is_named(tmp_path, args, message):
    setting = {"max_vel_x": 0.5, "max_vel_theta": 1.8, "weight_obstacle": 30.0, "inflation_radius": 0.5}
    (tmp_path / "s.json").write_text(json.dumps({"params": setting}))
    (tmp_path / "c.json").write_text(json.dumps([setting]))
    done = run_script(tmp_path, *args)
    assert done.returncode != 0
    assert message in done.stderr
