"""barn_gym.pipeline.stages: the stage table and what is derived from it."""

import pytest

from barn_gym.pipeline import config as cfg
from barn_gym.pipeline import stages


def test_the_order_and_the_first_stage_reading_each_section():
    assert stages.NAMES == ("vae", "fixed", "headroom", "pt", "rc", "pt2", "eval")
    assert stages.FIRST_STAGE_READING == {"run": "vae", "vae": "vae", "fixed": "fixed", "validate": "fixed",
                                          "headroom": "headroom", "pt": "pt", "rc": "rc", "pt2": "pt2",
                                          "eval": "eval"}
    assert set(stages.FIRST_STAGE_READING) == set(cfg.SECTIONS)  # every section is read by a stage
    for stage in stages.STAGES:
        assert all(stages.NAMES.index(n) < stages.NAMES.index(stage.name) for n in stage.needs)


def test_stages_are_named_in_the_methods_order():
    assert stages.parse_stages("eval, vae,pt") == ["vae", "pt", "eval"]
    with pytest.raises(cfg.ConfigError, match="unknown stage 'ppo'"):
        stages.parse_stages("vae,ppo")
    with pytest.raises(cfg.ConfigError, match="no stage named"):
        stages.parse_stages(" , ")


def test_the_world_sets_to_check_follow_what_the_stages_run_on():
    config = cfg.from_dict({})
    assert stages.world_set_keys(config, ["pt", "rc"]) == [("run", "world_set")]
    validating = cfg.replaced(config, "rc", validate_every=100)
    assert stages.world_set_keys(validating, ["pt", "rc"]) == [("run", "world_set"), ("validate", "world_set")]
    assert stages.world_set_keys(config, ["headroom"]) == [("validate", "world_set")]
    assert stages.world_set_keys(config, ["eval", "fixed", "vae"]) == [
        ("vae", "world_sets"), ("fixed", "world_set"), ("validate", "world_set"), ("eval", "world_set")]


def test_every_stage_module_has_its_runner():
    import importlib

    for stage in stages.STAGES:
        module = importlib.import_module(f"barn_gym.pipeline.stages.{stage.module}")
        assert callable(module.run), stage.name


def test_the_summary_has_a_line_per_stage():
    records = {
        "vae": {"seconds": 3.0, "scans": 100, "held_out_rmse_m": 0.1, "held_out_scans": 10,
                "encoder_check_max_abs_difference": 1e-7},
        "fixed": {"seconds": 5.0, "evaluations": 12, "validation_world_set": "barn:val",
                  "validation": {"success": 0.8, "time": 9.0, "score": 0.4}},
        "pt": {"seconds": 9.0, "env_steps": 200, "env_steps_per_second": 22.2, "gradient_steps": 150,
               "gradient_steps_per_second": 16.7, "policy_check_max_abs_difference": 2e-7, "policy_check_inputs": 64},
        "eval": {"seconds": 1.0},
    }
    records["headroom"] = {"seconds": 4.0, "evaluations": 9, "world_set": "barn:val",
                           "held_out": [{"score": 0.38}, {"score": 0.36, "paired_difference": -0.02, "paired_se": 0.01},
                                        {"score": 0.385, "paired_difference": 0.005, "paired_se": 0.004}]}
    lines = stages.summary(records, 7).splitlines()
    assert lines[0].startswith("seed 7: stage")
    assert lines[1].startswith("seed 7: vae") and "held-out RMSE 0.1000 m over 10 scans" in lines[1]
    assert "the best on barn:val: success 0.800" in lines[2]
    assert "       200        22        150        17  policy |PyTorch - C++| 2.0e-07 on 64 inputs" in lines[3]
    assert lines[4].endswith("Table I")
    assert "best constant 0.380, per-world 0.360 (-0.020 ± 0.010), shrunk 0.385 (+0.005 ± 0.004)" in lines[5]
