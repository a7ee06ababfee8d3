"""barn-train end to end on a tiny budget: every stage, its artefacts and checks, resuming,
forcing, missing earlier stages, bad configs, seeds, and the torchrl pt stage."""

import csv
import json

import msgpack
import pytest
from client_helpers import SMALL_WORLDS

from barn_gym.pipeline import cli
from barn_gym.pipeline import config as cfg

TINY = f"""
[run]
world_set = "{SMALL_WORLDS}"
workers = 2
[vae]
scans = 120
world_sets = ["{SMALL_WORLDS}", "gen:500:2"]
envs = 4
latent = 4
hidden = [16]
epochs = 2
batch_size = 32
[fixed]
world_set = "{SMALL_WORLDS}"
population = 2
generations = 1
finalists = 2
[pt]
steps = 48
envs = 4
learning_starts = 16
batch_size = 16
net = [16]
n_steps = 3
action_noise = 0.2
action_noise_final = 0.05
stuck_seconds = 5.0
validate_every = 24
[rc]
steps = 80
envs = 4
learning_starts = 40
batch_size = 16
net = [16]
w_effort = -0.1
w_progress = 1.0
feedback_without_band = true
init = "zero"
validate_every = 40
[pt2]
steps = 32
envs = 4
learning_starts = 8
warmup = "policy"
batch_size = 16
net = [16]
[validate]
world_set = "gen:30000:2"
runs = 1
[eval]
world_set = "gen:20000:2"
runs = 1
jobs = 2
"""


@pytest.fixture
def tiny(tmp_path):
    path = tmp_path / "tiny.toml"
    path.write_text(TINY)
    return path


def stage_record(root, stage):
    return json.loads((root / stage / "stage.json").read_text())


def test_two_seeds_run_every_stage_and_report_table_i_as_mean_and_std(tiny, tmp_path, capsys):
    out = tmp_path / "run"
    cli.main([str(tiny), "--out", str(out), "--seeds", "0,1"])
    for seed in (0, 1):
        root = out / f"seed-{seed}"
        assert stage_record(root, "vae")["encoder_check_max_abs_difference"] <= 1e-5
        assert stage_record(root, "vae")["held_out_rmse_m"] > 0
        for stage in ("pt", "rc", "pt2"):
            record = stage_record(root, stage)
            assert record["env_steps"] >= 32 and record["gradient_steps"] > 0
            assert record["policy_check_max_abs_difference"] <= 1e-5
            assert record["policy_check_inputs"] > 0
            assert (root / stage / "policy.msgpack").stat().st_size > 0
            assert (root / stage / "curve.png").read_bytes()[:4] == b"\x89PNG"
            assert any((root / stage / "tb").iterdir())  # TensorBoard events
        # The validated stages kept their validation curve and exported the best checkpoint.
        for stage in ("pt", "rc"):
            record = stage_record(root, stage)
            assert record["validations"] >= 2
            # The start (the first validation), or the best of the checkpoints that beat it by
            # the paired rule.
            with open(root / stage / "validation.csv", newline="") as f:
                validations = list(csv.DictReader(f))
            beating = [float(v["score"]) for v in validations if float(v["beats_start"])]
            expected = max(beating) if beating else float(validations[0]["score"])
            assert record["selected"]["score"] == pytest.approx(expected)
            assert (root / stage / "validation.png").read_bytes()[:4] == b"\x89PNG"
            assert (root / stage / "best_policy.msgpack").read_bytes() == (root / stage / "policy.msgpack").read_bytes()
        assert stage_record(root, "pt2")["validations"] == 0
        # The rc's face options reached its face, and the one that changes how the policy
        # runs is recorded in it (so the engine's frozen compensator acts as it was trained).
        rc_policy = msgpack.unpackb((root / "rc" / "policy.msgpack").read_bytes())
        assert rc_policy["face_config"]["feedback_without_band"] is True
        assert "w_progress" not in rc_policy["face_config"]  # a training signal only
        fixed = stage_record(root, "fixed")
        assert fixed["evaluations"] == 2 + 2 and set(fixed["params"]) == {
            "max_vel_x", "max_vel_theta", "weight_obstacle", "inflation_radius"}
        assert (root / "fixed" / "search.csv").read_text().count("\n") == 1 + 2
        rows = json.loads((root / "eval" / "rows.json").read_text())
        assert list(rows) == ["TEB+FC", "Fixed+FC", "Oracle+FC", "PT+FC", "PT+RC", "2PT+RC"]
        # Every row with runs of its own is paired with Fixed+FC's.
        assert rows["Fixed+FC"]["score_vs_fixed"] == 0.0 and "score_vs_fixed" not in rows["Oracle+FC"]
        assert rows["PT+FC"]["score_vs_fixed_se"] >= 0 and -1 <= rows["2PT+RC"]["success_vs_fixed"] <= 1
        # The headroom stage ran the fixed stage's settings and the untuned one on the
        # validation worlds, and the oracle row is at least the best of them in each world.
        headroom = json.loads((root / "headroom" / "headroom.json").read_text())
        assert len(headroom["candidates"]) == 3 and headroom["runs"] == 4 and headroom["splits"] == 6
        assert [r["choice"] for r in headroom["held_out"]][:2] == ["best constant", "per-world choice"]
        assert rows["Oracle+FC"]["score"] >= max(rows["TEB+FC"]["score"], rows["Fixed+FC"]["score"]) - 1e-9
        # The fixed row ran the fixed stage's setting.
        fixed_report = json.loads((root / "eval" / "Fixed_FC.json").read_text())
        assert fixed_report["config"]["params"]["max_vel_x"] == pytest.approx(fixed["params"]["max_vel_x"])
        assert fixed_report["config"]["policies"] == {}
        # The rows ran what they say: the evaluation reports name the frozen policies.
        report = json.loads((root / "eval" / "2PT_RC.json").read_text())
        assert report["config"]["controller"] == "rc50"
        assert report["config"]["policies"]["tuning"].endswith("pt2/policy.msgpack")
        assert json.loads((root / "eval" / "TEB_FC.json").read_text())["config"]["policies"] == {}
    table = json.loads((out / "table1.json").read_text())
    assert table["seeds"] == [0, 1]
    assert [r["method"] for r in table["rows"]] == ["TEB+FC", "Fixed+FC", "Oracle+FC", "PT+FC", "PT+RC", "2PT+RC"]
    assert all(len(r["measured"]["success"]["per_seed"]) == 2 for r in table["rows"])
    assert "±" in (out / "table1.md").read_text()
    assert (out / "table1.png").read_bytes()[:4] == b"\x89PNG"
    assert "Table I over seeds 0, 1" in capsys.readouterr().out


def test_resume_skips_finished_stages_and_force_redoes_them(tiny, tmp_path, capsys):
    out = tmp_path / "run"
    cli.main([str(tiny), "--out", str(out), "--stages", "vae,pt"])
    first = (out / "pt" / "stage.json").stat().st_mtime_ns
    with pytest.raises(SystemExit, match="holds an earlier run: --resume"):
        cli.main([str(tiny), "--out", str(out), "--stages", "vae,pt"])
    capsys.readouterr()
    cli.main([str(tiny), "--out", str(out), "--stages", "vae,pt", "--resume"])
    err = capsys.readouterr().err
    assert "vae is done" in err and "pt is done" in err
    assert (out / "pt" / "stage.json").stat().st_mtime_ns == first
    cli.main([str(tiny), "--out", str(out), "--stages", "pt", "--force"])
    assert (out / "pt" / "stage.json").stat().st_mtime_ns != first
    # Another config in the same folder is refused.
    other = tmp_path / "other.toml"
    other.write_text(TINY.replace("steps = 48", "steps = 64"))
    with pytest.raises(SystemExit, match=r"holds a run of another config .*--force --stages pt,rc,pt2,eval to redo "
                       r"what \[pt\] changes"):
        cli.main([str(other), "--out", str(out), "--resume"])


def test_the_refusal_of_another_config_names_the_stages_it_changes(tiny):
    config = cfg.load(tiny)
    saved = cfg.to_toml(config)
    changed = cfg.replaced(config, "eval", runs=3)
    assert cli.redo_hint(saved, changed) == "--force --stages eval to redo what [eval] changes"
    changed = cfg.replaced(changed, "validate", runs=2)
    assert cli.redo_hint(saved, changed) == ("--force --stages fixed,headroom,pt,rc,pt2,eval to redo what [validate], "
                                             "[eval] changes")
    assert cli.redo_hint("not = [toml", changed) == "--force to redo its stages"


def test_a_near_miss_of_a_shipped_config_name_is_suggested(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit, match="dem: no such config file; did you mean the shipped 'demo'"):
        cli.main(["dem", "--out", str(tmp_path / "run")])
    assert not (tmp_path / "run").exists()


def test_fewer_scans_than_world_sets_still_collect(tmp_path):
    path = tmp_path / "few.toml"
    path.write_text(TINY.replace("scans = 120", "scans = 3").replace(
        f'world_sets = ["{SMALL_WORLDS}", "gen:500:2"]', 'world_sets = ["gen:1:1", "gen:2:1", "gen:3:1", "gen:4:1"]'))
    cli.main([str(path), "--out", str(tmp_path / "run"), "--stages", "vae"])
    record = stage_record(tmp_path / "run", "vae")
    assert record["scans"] == 3 and record["train_scans"] == 2 and record["held_out_scans"] == 1


def test_a_stage_without_its_earlier_stages_fails_naming_them(tiny, tmp_path):
    with pytest.raises(SystemExit, match="needs the vae stage's vae.pt"):
        cli.main([str(tiny), "--out", str(tmp_path / "a"), "--stages", "pt"])
    with pytest.raises(SystemExit, match="needs the pt stage's policy.msgpack"):
        cli.main([str(tiny), "--out", str(tmp_path / "b"), "--stages", "eval"])


def world_sets(**given):
    """A config naming generated world sets everywhere but where `given` says."""
    sets = {"run": "default", "vae": '["default"]', "fixed": "default", "validate": "default", "eval": "default"}
    sets.update(given)
    return "".join(f"[{section}]\n{'world_sets' if section == 'vae' else 'world_set'} = "
                   f"{value if value.startswith('[') else chr(34) + value + chr(34)}\n"
                   for section, value in sets.items())


@pytest.mark.parametrize("text, args, named", [
    ("[pt]\nstepz = 3\n", [], "unknown key pt.stepz"),
    ("[eval]\nruns = 0\n", [], "eval.runs: 0 is outside"),
    ("", ["--stages", "vae,ppo"], "--stages: unknown stage 'ppo'"),
    ("", ["--seeds", "0,x"], "--seeds: expected comma-separated whole numbers"),
    ("", ["--seeds", "1,1"], "--seeds: expected distinct"),
    (world_sets(eval="barn:tset"), [], "eval.world_set: world set 'barn:tset'"),
    (world_sets(validate="gen:3"), [], "validate.world_set: world set 'gen:3'"),
    (world_sets(vae='["default", "nowhere"]'), [], "vae.world_sets: world set 'nowhere'"),
    (world_sets(fixed="barn:fit"), [], "fixed.world_set: world set 'barn:fit': needs the BARN dataset"),
    ("", [], "run.world_set: world set 'barn:fit': needs the BARN dataset"),
])
def test_a_bad_config_or_argument_fails_before_any_work(tmp_path, monkeypatch, text, args, named):
    monkeypatch.delenv("BARN_DATA_DIR", raising=False)  # barn: sets then need the dataset, named
    path = tmp_path / "bad.toml"
    path.write_text(text)
    out = tmp_path / "never"
    with pytest.raises(SystemExit, match=named):
        cli.main([str(path), "--out", str(out), *args])
    assert not out.exists()


def test_the_torchrl_trainer_runs_the_pt_stage(tiny, tmp_path):
    path = tmp_path / "torchrl.toml"
    # torchrl's TD3 is plain one-step TD3 without the validation runs.
    path.write_text(TINY.replace("[pt]\n", '[pt]\nalgo = "torchrl"\n').replace("n_steps = 3\n", "")
                    .replace("validate_every = 24\n", ""))
    out = tmp_path / "run"
    cli.main([str(path), "--out", str(out), "--stages", "vae,pt"])
    record = stage_record(out, "pt")
    assert record["algo"] == "torchrl"
    assert record["gradient_steps"] > 0 and record["episodes"] >= 0
    assert record["policy_check_max_abs_difference"] <= 1e-5
    assert (out / "pt" / "torchrl_td3.pt").is_file()


def test_without_the_training_extra_nothing_is_written(tiny, tmp_path, monkeypatch):
    # `pip install barn-gym` without [train] installs barn-train but not torch and SB3.
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name in ("torch", "stable_baselines3") else real(name, *a))
    out = tmp_path / "never"
    with pytest.raises(SystemExit, match=r"training extra \(missing: torch, stable_baselines3\).*barn-gym\[train\]"):
        cli.main([str(tiny), "--out", str(out)])
    assert not out.exists()


def test_a_residual_tuner_acts_around_the_fixed_setting_and_exports_its_map(tiny, tmp_path):
    import msgpack
    import numpy as np

    from barn_gym.pipeline.policy_check import engine_outputs
    from barn_gym.wire import unpack_array

    path = tmp_path / "residual.toml"
    options = '\naction = "residual"\nresidual_scale = 0.3\n'
    path.write_text(TINY.replace("[pt]\n", '[pt]\ninit = "fixed"\nnoise_hold = 3\nstep_penalty = -0.1' + options)
                    .replace("[pt2]\n", "[pt2]" + options))
    out = tmp_path / "run"
    cli.main([str(path), "--out", str(out), "--stages", "vae,fixed,pt,rc,pt2"])
    setting = json.loads((out / "fixed" / "setting.json").read_text())["action"]
    for stage in ("pt", "pt2"):
        assert stage_record(out, stage)["policy_check_max_abs_difference"] <= 1e-5
        data = (out / stage / "policy.msgpack").read_bytes()
        document = msgpack.unpackb(data, raw=False)
        assert document["output_scale"] == pytest.approx(0.3)
        np.testing.assert_allclose(unpack_array(document["output_offset"]), setting, atol=1e-6)
        # Whatever the state, the raw output stays within the scale of the setting.
        inputs = dict(np.load(out / stage / "check_inputs.npz"))
        raw = engine_outputs(data, inputs)
        assert np.all(np.abs(raw - np.asarray(setting, np.float32)) <= 0.3 + 1e-5)
    # The validations ran the exported (mapped) policy.
    with open(out / "pt" / "validation.csv", newline="") as f:
        assert len(list(csv.DictReader(f))) >= 2
    assert "step_penalty = -0.1" in (out / "config.toml").read_text()


def test_an_asymmetric_critic_sees_more_and_the_exported_actor_reads_its_own_state(tiny, tmp_path, capsys):
    import numpy as np
    from stable_baselines3 import TD3

    path = tmp_path / "asymmetric.toml"
    critics = '\ncritic_observe = ["goal", "stuck_for", "time"]\n'
    path.write_text(TINY.replace("[pt]\n", '[pt]\nobserve = ["velocity"]' + critics)
                    .replace("[pt2]\n", '[pt2]\nobserve = ["velocity"]' + critics))
    out = tmp_path / "run"
    # A run that stops after pt gets the Table I rows it has, and is told which it lacks.
    cli.main([str(path), "--out", str(out), "--stages", "vae,fixed,pt,eval"])
    rows = json.loads((out / "eval" / "rows.json").read_text())
    assert set(rows) == {"TEB+FC", "Fixed+FC", "PT+FC"}
    err = capsys.readouterr().err
    assert "row PT+RC left out: the rc stage has not run" in err
    assert "row 2PT+RC left out: the pt2 and rc stages have not run" in err
    cli.main([str(path), "--out", str(out), "--stages", "rc,pt2", "--resume"])
    latent = 4
    for stage in ("pt", "pt2"):
        assert stage_record(out, stage)["policy_check_max_abs_difference"] <= 1e-5
        document = msgpack.unpackb((out / stage / "policy.msgpack").read_bytes(), raw=False)
        assert document["face_config"]["observe"] == ["velocity"]
        assert [i["key"] for i in document["inputs"]] == ["obs:scan", "obs:velocity"]
        model = TD3.load(out / stage / "policy_model.zip", device="cpu")
        assert model.actor.mu[0].in_features == latent + 2
        assert model.critic.qf0[0].in_features == latent + 2 + 2 + 1 + 1 + 4  # + goal, stuck_for, time; action
        assert set(dict(np.load(out / stage / "check_inputs.npz"))) == {"scan", "velocity"}


def test_a_dwa_tuner_runs_every_stage_and_names_its_rows_after_the_planner(tiny, tmp_path):
    path = tmp_path / "dwa.toml"
    observe = '\nobserve = ["goal", "params"]\n'
    path.write_text(TINY.replace("[run]\n", '[run]\nplanner = "dwa"\n').replace("[pt]\n", "[pt]" + observe)
                    .replace("[pt2]\n", "[pt2]" + observe))
    out = tmp_path / "run"
    cli.main([str(path), "--out", str(out), "--stages", "vae,fixed,pt,eval"])  # APPLR's stages (DWA is slow)
    setting = json.loads((out / "fixed" / "setting.json").read_text())["params"]
    assert list(setting) == ["max_vel_x", "max_vel_theta", "vx_samples", "vtheta_samples", "path_distance_bias",
                             "goal_distance_bias", "inflation_radius"]
    assert all(setting[name] == round(setting[name]) for name in ("vx_samples", "vtheta_samples"))  # whole
    document = msgpack.unpackb((out / "pt" / "policy.msgpack").read_bytes(), raw=False)
    assert document["face_config"]["planner"] == "dwa"
    assert len(document["face_config"]["tuned_params"]) == 7
    rows = json.loads((out / "eval" / "rows.json").read_text())
    assert set(rows) == {"DWA+FC", "Fixed+FC", "PT+FC"}
    table = (out / "eval" / "table1.md").read_text()
    assert "| DWA+FC |" in table and "planner dwa" in table
    assert "(the paper tunes TEB)" in table and "| 70 |" not in table
