"""A TD3 stage killed mid-run goes on from its last checkpoint with --resume: the steps, the
gradient steps and the learning curve from before the kill are kept, not redone."""

import json
import os
import pathlib
import pickle
import signal
import subprocess
import sys
import time

from client_helpers import SMALL_WORLDS

from barn_gym.pipeline import cli

CONFIG = f"""
[run]
world_set = "{SMALL_WORLDS}"
workers = 1
checkpoint_minutes = 0.0     # a checkpoint at every round
[vae]
scans = 64
world_sets = ["{SMALL_WORLDS}"]
envs = 4
latent = 4
hidden = [16]
epochs = 1
batch_size = 32
[pt]
steps = 600
envs = 4
learning_starts = 16
batch_size = 16
net = [16]
n_steps = 2
action_noise = 0.2
action_noise_final = 0.05
[pt2]
net = [16]
"""


def checkpointed_steps(folder: pathlib.Path) -> int:
    try:
        with open(folder / "checkpoint" / "state.pkl", "rb") as f:
            return int(pickle.load(f)["num_timesteps"])
    except (OSError, EOFError, pickle.UnpicklingError, KeyError):
        return 0  # none yet, or being replaced


def test_a_killed_stage_goes_on_from_its_checkpoint(tmp_path):
    config = tmp_path / "resume.toml"
    config.write_text(CONFIG)
    out = tmp_path / "run"
    cli.main([str(config), "--out", str(out), "--stages", "vae"])
    command = [sys.executable, "-m", "barn_gym.pipeline", str(config), "--out", str(out), "--stages", "pt",
               "--resume"]
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                               start_new_session=True, env=dict(os.environ))
    try:
        deadline = time.monotonic() + 240
        while checkpointed_steps(out / "pt") < 200:
            assert process.poll() is None, f"the stage ended before it was killed: {process.stderr.read()}"
            assert time.monotonic() < deadline, "no checkpoint past 200 steps within 4 minutes"
            time.sleep(0.2)
    finally:
        os.killpg(process.pid, signal.SIGKILL)  # the stage and its local server, mid-run
        process.wait()
    assert not (out / "pt" / "stage.json").exists()
    with open(out / "pt" / "checkpoint" / "state.pkl", "rb") as f:
        before = pickle.load(f)
    assert 200 <= before["num_timesteps"] < 600
    cli.main([str(config), "--out", str(out), "--stages", "pt", "--resume"])
    record = json.loads((out / "pt" / "stage.json").read_text())
    assert record["sessions"] == 2
    assert record["env_steps"] == 600
    assert record["gradient_steps"] > before["n_updates"]
    assert not (out / "pt" / "checkpoint").exists()  # a finished stage keeps no checkpoint
    # The episodes finished before the kill are still in the learning curve, in order.
    lines = (out / "pt" / "curve.csv").read_text().splitlines()[1:]
    steps = [int(line.split(",")[0]) for line in lines]
    assert steps == sorted(steps)
    assert len([s for s in steps if s <= before["num_timesteps"]]) == len(before["rows"]) > 0
