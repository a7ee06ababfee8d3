"""barn-eval from the outside: the JSON report's schema and averaging, rendering, errors."""

import json
import os
import subprocess

import pytest
from barn_paths import build_dir


@pytest.fixture(scope="session")
def barn_eval():
    exe = build_dir() / "bin" / "barn-eval"
    if not exe.exists():
        pytest.fail(f"{exe} is missing: run `make build` first")
    return exe


def run(exe, *args, check=True, env=None):
    full_env = dict(os.environ)
    full_env.pop("BARN_DATA_DIR", None)
    full_env.update(env or {})
    result = subprocess.run([str(exe), *map(str, args)], capture_output=True, text=True, env=full_env,
                            timeout=300)
    if check and result.returncode != 0:
        raise AssertionError(f"{args} failed ({result.returncode}): {result.stderr}")
    return result


def test_dynamic_worlds_are_evaluated_scored_and_drawn(barn_eval, tmp_path):
    out, render = tmp_path / "dyna.json", tmp_path / "pictures"
    run(barn_eval, "--worlds", "dyna:easy:2:2", "--runs", "2", "--out", out, "--render", render, "--quiet")
    report = json.loads(out.read_text())
    assert [w["world"] for w in report["worlds"]] == ["dyna:easy:2:0", "dyna:easy:2:1"]
    for world in report["worlds"]:
        for r in world["runs"]:
            # BARN's score with the 20 m start-goal distance: T_opt 10 s, T clipped to [20, 80] s.
            expected = 10.0 / min(max(r["time"], 20.0), 80.0) if r["success"] else 0.0
            assert r["score"] == pytest.approx(expected)
    assert sorted(p.name for p in render.iterdir()) == ["dyna_easy_2_0.png", "dyna_easy_2_1.png"]
    again = tmp_path / "again.json"
    run(barn_eval, "--worlds", "dyna:easy:2:2", "--runs", "2", "--out", again, "--quiet")
    assert json.loads(again.read_text())["worlds"] == report["worlds"]  # bit for bit from the seed


def test_report_has_the_documented_schema_and_averages(barn_eval, tmp_path):
    out = tmp_path / "report.json"
    result = run(barn_eval, "--worlds", "gen:3:3", "--runs", 2, "--jobs", 2, "--out", out,
                 "--param", "max_vel_x=1.2", "--render", tmp_path / "pictures")
    report = json.loads(out.read_text())
    assert [w["world"] for w in report["worlds"]] == ["gen:3:0", "gen:3:1", "gen:3:2"]
    keys = {"success", "collision", "timeout", "time", "score", "tracking_error", "tracking_error_true"}
    for world in report["worlds"]:
        assert len(world["runs"]) == 2
        for r in world["runs"]:
            assert set(r) == keys
            assert r["success"] + r["collision"] + r["timeout"] == 1
            assert 0 <= r["score"] <= 0.5
    summary = report["summary"]
    assert set(summary) == keys | {"episodes", "sim_seconds", "wall_seconds"}
    assert summary["episodes"] == 6
    per_world = [sum(r["success"] for r in w["runs"]) / 2 for w in report["worlds"]]
    assert summary["success"] == pytest.approx(sum(per_world) / 3)
    per_world_score = [sum(r["score"] for r in w["runs"]) / 2 for w in report["worlds"]]
    assert summary["score"] == pytest.approx(sum(per_world_score) / 3)
    successful = [[r["time"] for r in w["runs"] if r["success"]] for w in report["worlds"]]
    times = [sum(t) / len(t) for t in successful if t]
    if times:
        assert summary["time"] == pytest.approx(sum(times) / len(times))
    assert report["config"]["params"]["max_vel_x"] == 1.2
    assert report["config"]["controller"] == "fc10"
    assert report["config"]["profile"] == "gazebo" and report["config"]["teb"] == "profile"
    pictures = sorted(p.name for p in (tmp_path / "pictures").iterdir())
    assert pictures == ["gen_3_0.png", "gen_3_1.png", "gen_3_2.png"]
    assert "success" in result.stdout and "real time" in result.stdout


def test_jobs_do_not_change_the_report(barn_eval, tmp_path):
    reports = []
    for jobs in (1, 2):
        out = tmp_path / f"r{jobs}.json"
        run(barn_eval, "--worlds", "gen:9:2", "--jobs", jobs, "--seed", 5, "--out", out, "--quiet")
        report = json.loads(out.read_text())
        report["summary"].pop("wall_seconds")
        reports.append(report)
    assert reports[0] == reports[1]


def test_real_barn_worlds_are_evaluated(barn_eval, barn_data_dir, tmp_path):
    out = tmp_path / "barn.json"
    run(barn_eval, "--worlds", "barn:0,6", "--out", out, "--quiet", env={"BARN_DATA_DIR": str(barn_data_dir)})
    report = json.loads(out.read_text())
    assert [w["world"] for w in report["worlds"]] == ["barn:0", "barn:6"]
    assert report["summary"]["sim_seconds"] > 10


def test_teb_defaults_replace_the_profiles_teb(barn_eval, tmp_path):
    # TEB's own defaults (max_vel_x 0.4 m/s, dt_ref 0.3 s) instead of applr's, in the report.
    out = tmp_path / "report.json"
    run(barn_eval, "--worlds", "gen:3:1", "--teb", "teb-defaults", "--out", out)
    config = json.loads(out.read_text())["config"]
    assert config["teb"] == "teb-defaults"
    assert config["params"]["max_vel_x"] == 0.4 and config["params"]["dt_ref"] == 0.3


def test_list_params_names_ranges(barn_eval):
    listing = run(barn_eval, "--list-params").stdout
    assert "max_vel_x" in listing and "inflation_radius" in listing and "weight_obstacle" in listing
    assert listing.split()[:7] == ["name", "unit", "gazebo", "ideal", "min", "max", "values"]
    rows = {line.split()[0]: line.split() for line in run(barn_eval, "--list-params", "--planner", "dwa")
            .stdout.splitlines()[1:]}
    assert rows["vx_samples"][6] == "whole" and rows["max_vel_x"][6] == "real"


@pytest.mark.parametrize("args, needle", [
    ([], "--out FILE is required"),
    (["--out", "x.json", "--controller", "pid"], "--controller: pid not in"),
    (["--out", "x.json", "--controller", "rc50"], "rc50 needs a compensation policy"),
    (["--out", "x.json", "--param", "max_vel_x"], "NAME=VALUE"),
    (["--out", "x.json", "--param", "warp=3"], "unknown parameter 'warp'"),
    (["--out", "x.json", "--param", "max_vel_x=fast"], "needs a number"),
    (["--out", "x.json", "--param", "max_vel_x=9"], "outside [0.05"),
    (["--out", "x.json", "--runs", "0"], "--runs: must be an integer in [1, 1000], got '0'"),
    (["--out", "x.json", "--jobs", "x"], "--jobs: must be an integer"),
    (["--out", "x.json", "--worlds", "barn:all"], "BARN_DATA_DIR"),
    (["--out", "x.json", "--drive", "tank"], "--drive: tank not in"),
    (["--out", "x.json", "--profile", "real"], "--profile: real not in"),
    (["--out", "x.json", "--teb", "fast"], "--teb: fast not in"),
    (["--bogus"], "not expected: --bogus"),
    (["--out", "--quiet"], "a file name, not an option"),
])
def test_bad_arguments_get_a_clear_error(barn_eval, tmp_path, args, needle):
    report = tmp_path / "x.json"
    args = [str(report) if a == "x.json" else a for a in args]
    result = run(barn_eval, *args, check=False)
    assert result.returncode == 2, result.stderr
    assert needle in result.stderr
    assert not report.exists(), "a failed run leaves no report file behind"


def test_unwritable_output_fails_before_work(barn_eval, tmp_path):
    result = run(barn_eval, "--out", tmp_path / "missing" / "dir" / "r.json", check=False)
    assert result.returncode == 1
    assert "cannot open for writing" in result.stderr


def tuning_policy_bytes(action):
    """A frozen tuning policy with a constant output: max_vel_x at `action` in [0.2, 2.0]."""
    import msgpack
    import numpy as np
    from barn_raw_client import array

    return msgpack.packb({
        "format": "barn-gym-policy", "version": 1, "face": "tuning",
        "face_config": {"tuned_params": ["max_vel_x"], "param_low": [0.2], "param_high": [2.0]},
        "inputs": [{"key": "obs:scan", "size": 720}],
        "layers": [{"weight": array(np.zeros((1, 720), "<f4")), "bias": array(np.asarray([action], "<f4")),
                    "activation": "linear"}],
    }, use_bin_type=True)


def test_frozen_policies_drive_the_evaluation(barn_eval, tmp_path):
    from barn_raw_client import policy_bytes

    tuning, compensation = tmp_path / "tuning.msgpack", tmp_path / "compensation.msgpack"
    tuning.write_bytes(tuning_policy_bytes(1.0))  # 2 m/s
    compensation.write_bytes(policy_bytes(dw=0.3))
    common = ["--worlds", "gen:3:2", "--runs", 1, "--jobs", 2]
    run(barn_eval, *common, "--out", tmp_path / "a.json")
    plain = json.loads((tmp_path / "a.json").read_text())
    run(barn_eval, *common, "--tuning-policy", tuning, "--out", tmp_path / "b.json")
    tuned = json.loads((tmp_path / "b.json").read_text())
    assert tuned["config"]["policies"] == {"tuning": str(tuning)}
    assert tuned["config"]["controller"] == "fc10"
    assert plain["config"]["policies"] == {}
    # 2 m/s instead of the default 0.5 m/s: the successful runs finish sooner.
    assert tuned["summary"]["time"] < plain["summary"]["time"]
    result = run(barn_eval, *common, "--tuning-policy", tuning, "--compensation-policy", compensation,
                 "--out", tmp_path / "c.json")
    both = json.loads((tmp_path / "c.json").read_text())
    assert both["config"]["controller"] == "rc50"  # the default with a compensation policy
    assert both["config"]["policies"] == {"tuning": str(tuning), "compensation": str(compensation)}
    assert both["worlds"] != tuned["worlds"]
    assert f"compensation policy {compensation}" in result.stdout


def test_policy_misfits_are_named(barn_eval, tmp_path):
    from barn_raw_client import policy_bytes

    compensation = tmp_path / "compensation.msgpack"
    compensation.write_bytes(policy_bytes())
    garbage = tmp_path / "garbage.msgpack"
    garbage.write_bytes(b"\x93not a policy")
    out = tmp_path / "x.json"
    cases = [
        (["--compensation-policy", compensation, "--controller", "fc10"], "drives controller rc50, not fc10"),
        (["--tuning-policy", compensation], f"tuning policy {compensation}: it was trained on the compensation"),
        (["--tuning-policy", tmp_path / "missing.msgpack"], f"tuning policy {tmp_path / 'missing.msgpack'}"),
        (["--compensation-policy", garbage], f"compensation policy {garbage}"),
    ]
    for args, needle in cases:
        result = run(barn_eval, "--out", out, *args, check=False)
        assert result.returncode == 2, (args, result.stderr)
        assert needle in result.stderr, (args, result.stderr)
        assert not out.exists()
