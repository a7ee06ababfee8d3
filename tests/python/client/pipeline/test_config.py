"""barn_gym.pipeline.config: defaults filled in, every bad key or value named."""

import dataclasses

import pytest

from barn_gym.pipeline import config as cfg


def test_an_empty_config_takes_every_default():
    config = cfg.from_dict({})
    assert set(cfg.SCHEMA) == set(cfg.SECTIONS)
    assert config.pt.steps == cfg.TD3_KEYS["steps"].default
    assert config.eval.world_set == "barn:test"
    assert config == cfg.Config()


def test_every_setting_carries_its_help_and_a_checkable_default():
    for section, keys in cfg.SCHEMA.items():
        for name, key in keys.items():
            assert key.help, f"{section}.{name} has no help"
            cfg.from_dict({section: {name: key.default}})  # the default passes its own check


def test_settings_are_frozen_and_replaced_by_section():
    config = cfg.from_dict({})
    with pytest.raises(dataclasses.FrozenInstanceError):
        config.pt.steps = 3  # type: ignore[misc]
    changed = cfg.replaced(config, "pt", steps=3)
    assert changed.pt.steps == 3 and config.pt.steps == cfg.TD3_KEYS["steps"].default
    assert changed.rc == config.rc


@pytest.mark.parametrize("name", cfg.BUILTIN_CONFIGS)
def test_the_shipped_configs_load(name):
    config = cfg.load(cfg.builtin(name))
    assert config.run.planner == ("dwa" if name == "applr" else "teb")
    assert config.pt2.net == config.pt.net


@pytest.mark.parametrize("raw, named", [
    ({"ppo": {}}, "unknown section [ppo]"),
    ({"pt": {"stepz": 3}}, "unknown key pt.stepz"),
    ({"pt": {"steps": "many"}}, "pt.steps: expected a number"),
    ({"pt": {"steps": 1.5}}, "pt.steps: expected a whole number"),
    ({"pt": {"steps": 0}}, "pt.steps: 0 is outside"),
    ({"vae": {"scans": 1}}, "vae.scans: 1 is outside"),
    ({"rc": {"gamma": 1.5}}, "rc.gamma: 1.5 is outside"),
    ({"run": {"profile": "mujoco"}}, "run.profile: 'mujoco' is not one of gazebo, ideal"),
    ({"run": {"laser_noise": 1}}, "run.laser_noise: expected true or false"),
    ({"vae": {"hidden": []}}, "vae.hidden: expected a non-empty list of layer widths"),
    ({"pt": {"net": [64, 0]}}, "pt.net: expected a non-empty list of layer widths"),
    ({"pt": {"observe": ["lidar"]}, "pt2": {"observe": ["lidar"]}}, "pt.observe: unknown key 'lidar'"),
    ({"rc": {"observe": ["goal"]}}, "unknown key rc.observe"),
    ({"rc": {"stuck_seconds": 5.0}}, "unknown key rc.stuck_seconds"),
    ({"pt": {"w_effort": -1.0}}, "unknown key pt.w_effort"),
    ({"rc": {"w_effort": 0.5}}, "rc.w_effort: 0.5 is outside"),
    ({"rc": {"init": "fixed"}}, "rc.init: 'fixed' is not one of random, zero"),
    ({"rc": {"reward_pose": "odom"}}, "rc.reward_pose: 'odom' is not one of estimate, true"),
    ({"pt": {"reward_pose": "true"}}, "unknown key pt.reward_pose"),
    ({"pt": {"init": "zero"}}, "pt.init: 'zero' is not one of random, fixed"),
    ({"pt": {"stuck_seconds": -1.0}}, "pt.stuck_seconds: -1.0 is outside"),
    ({"pt": {"warmup": "demo"}}, "pt.warmup: 'demo' is not one of random, policy"),
    ({"pt": {"select": "first"}}, "pt.select: 'first' is not one of best, last"),
    ({"pt": {"n_steps": 0}}, "pt.n_steps: 0 is outside"),
    ({"pt": {"algo": "torchrl", "validate_every": 100}}, "pt.algo: torchrl runs plain TD3"),
    ({"run": {"overlap": "yes"}}, "run.overlap: expected true or false"),
    ({"fixed": {"population": 1}}, "fixed.population: 1 is outside"),
    ({"pt": {"observe": ["goal"]}}, "pt2.observe must equal pt.observe"),
    ({"pt": {"critic_observe": ["time"]}}, "pt2.critic_observe must equal pt.critic_observe"),
    ({"pt": {"critic_observe": ["clock"]}}, "pt.critic_observe: unknown key 'clock'"),
    ({"pt": {"critic_observe": ["time", "time"]}}, "pt.critic_observe: a key is named twice"),
    ({"pt": {"observe": ["goal"], "critic_observe": ["goal"]},
      "pt2": {"observe": ["goal"], "critic_observe": ["goal"]}},
     "pt.critic_observe: 'goal' is in observe already"),
    ({"pt": {"algo": "torchrl", "critic_observe": ["time"]}, "pt2": {"critic_observe": ["time"]}},
     "pt.critic_observe: an asymmetric critic trains with sb3 only"),
    ({"pt": {"action": "residual"}}, "pt2.action must equal pt.action"),
    ({"pt": {"action": "residual", "algo": "torchrl"}, "pt2": {"action": "residual"}},
     "pt.action: residual actions train with sb3 only"),
    ({"pt": {"residual_scale": 0.0}}, "pt.residual_scale: 0.0 is outside"),
    ({"rc": {"noise_hold": 0}}, "rc.noise_hold: 0 is outside"),
    ({"pt": {"net": [32]}}, "pt2.net must equal pt.net"),
    ({"rc": {"algo": "torchrl"}}, "rc.algo: torchrl trains the pt stage only"),
    ({"vae": {"world_sets": []}}, "vae.world_sets must name at least one world set"),
    ({"eval": "barn:test"}, "[eval] must be a table"),
    ({"headroom": {"grid": ["max_vel_x"]}}, "headroom.grid: expected 'parameter=v1,v2,...'"),
    ({"headroom": {"grid": ["max_vel_x=fast"]}}, "headroom.grid: expected 'parameter=v1,v2,...'"),
    ({"headroom": {"runs": 1}}, "headroom.runs: 1 is outside"),
])
def test_a_bad_key_or_value_is_named(raw, named):
    with pytest.raises(cfg.ConfigError) as error:
        cfg.from_dict(raw, "my.toml")
    assert named in str(error.value)
    assert str(error.value).startswith("my.toml: ")


def test_bad_files_are_named(tmp_path):
    with pytest.raises(cfg.ConfigError, match="cannot read"):
        cfg.load(tmp_path / "missing.toml")
    broken = tmp_path / "broken.toml"
    broken.write_text("[pt\nsteps = 3\n")
    with pytest.raises(cfg.ConfigError, match="broken.toml: not valid TOML"):
        cfg.load(broken)


def test_the_saved_config_reads_back_the_same():
    config = cfg.from_dict({"pt": {"steps": 123, "observe": ["goal"]}, "pt2": {"observe": ["goal"]},
                            "run": {"data_dir": 'a "quoted" \\ path'}})
    import tomllib

    assert cfg.from_dict(tomllib.loads(cfg.to_toml(config))) == config
