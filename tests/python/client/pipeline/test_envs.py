"""barn_gym.pipeline.envs: the envs' keyword arguments from [run], the scan a face gives, and
the face config a frozen policy records."""

import numpy as np

from barn_gym.pipeline import envs
from barn_gym.pipeline.config import RunSettings

SPEC = {"observation": [{"key": "obs:scan", "shape": [360]}, {"key": "obs:goal", "shape": [2]}],
        "config": [{"name": "laser_clip", "default": 2.0}, {"name": "tuned_params", "default": ["max_vel_x"]},
                   {"name": "param_low", "default": [0.2]}, {"name": "observe", "default": []},
                   {"name": "stuck_seconds", "default": 0}]}


class _FakeEnv:
    def __init__(self, config):
        self.server_spec = SPEC
        self.config = config


def test_env_kwargs_come_from_the_run_settings():
    assert envs.env_kwargs(RunSettings(workers=3), "gen:1:2") == {
        "world_set": "gen:1:2", "profile": "gazebo", "planner": "teb", "laser_noise": True, "server_workers": 3}
    assert envs.env_kwargs(RunSettings(data_dir="/barn"))["data_dir"] == "/barn"
    assert envs.env_kwargs(RunSettings())["world_set"] == "barn:fit"


def test_the_scan_is_the_faces_beams_and_clip():
    assert envs.scan_spec_of(_FakeEnv({})) == (360, 2.0)
    assert envs.scan_spec_of(_FakeEnv({"laser_clip": 3.5})) == (360, 3.5)


def test_the_face_config_a_policy_records_is_given_or_the_default():
    venv = type("SB3", (), {"venv": _FakeEnv({"param_low": (np.float32(0.5),), "stuck_seconds": 3})})()
    config = envs.face_config(venv, ("laser_clip", "tuned_params", "param_low", "observe", "stuck_seconds"))
    assert config == {"laser_clip": 2.0, "tuned_params": ["max_vel_x"], "param_low": [0.5], "stuck_seconds": 3.0}
    assert isinstance(config["stuck_seconds"], float)  # numbers as floats; the empty observe left out
