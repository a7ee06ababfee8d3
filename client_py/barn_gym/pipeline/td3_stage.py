"""One TD3 stage with stable-baselines3 (pt, rc, pt2): a vector env of feature vectors,
TD3 with the stage's hyper-parameters and a gradient-steps ratio, a callback that keeps the
progress bar, the learning curve (episode return and outcome per finished episode),
TensorBoard scalars and a reservoir of raw observations for the exporter's check."""

from __future__ import annotations

import pathlib
import time
from typing import Any

import numpy as np
import torch
from stable_baselines3 import TD3
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.noise import NormalActionNoise

from barn_gym._types import Array
from barn_gym.pipeline.features import FeatureVecEnv
from barn_gym.pipeline.plots import write_curve
from barn_gym.pipeline.policy_check import InputReservoir
from barn_gym.pipeline.progress import TensorBoard, bar


def train_schedule(envs: int, ratio: float) -> tuple[int, int]:
    """(train_freq in vector steps, gradient_steps per training) giving `ratio` gradient steps
    per env step as nearly as whole numbers allow."""
    per_vector_step = ratio * envs
    if per_vector_step >= 1:
        return 1, max(1, round(per_vector_step))
    return max(1, round(1 / per_vector_step)), 1


class StageCallback(BaseCallback):
    def __init__(self, total: int, name: str, curve_path: pathlib.Path, board: TensorBoard, seed: int) -> None:
        super().__init__()
        self.total, self.name, self.curve_path, self.board = total, name, curve_path, board
        self.reservoir = InputReservoir(seed)
        self.returns: Array | None = None
        self.rows: list[dict[str, Any]] = []

    def _on_training_start(self) -> None:
        self.bar = bar(self.total, self.name, "step")
        self.returns = np.zeros(self.training_env.num_envs)

    def _on_step(self) -> bool:
        env = self.training_env
        assert isinstance(env, FeatureVecEnv) and self.returns is not None
        if env.last_raw is not None:
            self.reservoir.add(env.last_raw)
        rewards, dones, infos = self.locals["rewards"], self.locals["dones"], self.locals["infos"]
        self.returns += rewards
        for j in np.flatnonzero(dones):
            self.rows.append(episode_row(self.num_timesteps, float(self.returns[j]), infos[int(j)]))
            log_episode(self.board, self.name, self.rows[-1])
            self.returns[j] = 0.0
        self.bar.update(env.num_envs)
        if self.rows and self.n_calls % 50 == 0:
            recent = self.rows[-50:]
            self.bar.set_postfix(ret=f"{np.mean([r['return'] for r in recent]):.1f}")
        return True

    def _on_training_end(self) -> None:
        self.bar.close()
        write_curve(self.rows, self.curve_path)


def episode_row(env_steps: int, episode_return: float, info: dict[str, Any]) -> dict[str, Any]:
    """A finished episode for the learning curve: its return and outcome."""
    row = {"env_steps": env_steps, "return": episode_return}
    for key in ("success", "collision", "timeout", "navigation_done", "tracking_error", "time"):
        if key in info:
            row[key] = float(info[key])
    return row


def log_episode(board: TensorBoard, name: str, row: dict[str, Any]) -> None:
    board.scalar(f"{name}/episode_return", row["return"], row["env_steps"])
    if "success" in row:
        board.scalar(f"{name}/success", row["success"], row["env_steps"])


def train_td3(name: str, venv: FeatureVecEnv, settings: dict[str, Any], seed: int, out: pathlib.Path,
              init_from: pathlib.Path | None = None) -> tuple[TD3, dict[str, Any], dict[str, Array]]:
    """Trains TD3 for settings["steps"] env steps; writes model.zip and curve.csv into `out`.
    Returns the model, the throughput report and the recorded raw check inputs."""
    width = int(np.prod(venv.action_space.shape or (1,)))
    train_freq, gradient_steps = train_schedule(venv.num_envs, settings["gradient_steps_ratio"])
    model = TD3(
        "MlpPolicy", venv, learning_rate=settings["learning_rate"], buffer_size=settings["buffer_size"],
        learning_starts=settings["learning_starts"], batch_size=settings["batch_size"], tau=settings["tau"],
        gamma=settings["gamma"], train_freq=(train_freq, "step"), gradient_steps=gradient_steps,
        action_noise=NormalActionNoise(np.zeros(width), settings["action_noise"] * np.ones(width)),
        policy_delay=settings["policy_delay"], target_policy_noise=settings["target_noise"],
        target_noise_clip=settings["target_noise_clip"], policy_kwargs={"net_arch": list(settings["net"])},
        seed=seed, verbose=0, device="cpu")
    if init_from is not None:
        model.set_parameters(str(init_from), exact_match=True, device="cpu")
    board = TensorBoard(out / "tb")
    callback = StageCallback(settings["steps"], name, out / "curve.csv", board, seed)
    start = time.perf_counter()
    try:
        model.learn(total_timesteps=settings["steps"], callback=callback)
    finally:
        board.close()
    seconds = time.perf_counter() - start
    model.save(out / "model.zip")
    report = {
        "env_steps": int(model.num_timesteps), "gradient_steps": int(model._n_updates),
        "seconds": seconds, "env_steps_per_second": model.num_timesteps / seconds,
        "gradient_steps_per_second": model._n_updates / seconds, "envs": venv.num_envs,
        "train_freq_vector_steps": train_freq, "gradient_steps_per_train": gradient_steps,
        "episodes": len(callback.rows), "torch_threads": torch.get_num_threads(),
    }
    return model, report, callback.reservoir.arrays()
