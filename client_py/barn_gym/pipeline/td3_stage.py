"""One TD3 stage with stable-baselines3 (pt, rc, pt2): a vector env of feature vectors, the
pipeline's TD3 (barn_gym.pipeline.learner: n-step returns, a noise schedule, collection
overlapped with learning) with the stage's hyper-parameters, and around it

- a callback that keeps the progress bar, the learning curve (episode return and outcome
  per finished episode), TensorBoard scalars and a reservoir of raw observations for the
  exporter's check;
- validation of the whole stack every `validate_every` env steps (barn_gym.pipeline.
  validation), keeping the best checkpoint;
- a checkpoint every `checkpoint_minutes` (networks, optimisers, replay buffer, noise and
  random-generator states, step counts, the curve so far) from which a killed stage goes on
  (`resume`): the envs start new episodes there, everything else continues.
"""

from __future__ import annotations

import os
import pathlib
import pickle
import random
import shutil
import time
from collections.abc import Callable
from typing import Any

import numpy as np
import torch
from stable_baselines3.common.callbacks import BaseCallback

from barn_gym._types import Array
from barn_gym.pipeline.asymmetric_policy import AsymmetricTD3Policy
from barn_gym.pipeline.config import RunSettings, Td3Settings
from barn_gym.pipeline.features import FeatureVecEnv
from barn_gym.pipeline.learner import OverlappedTD3, ScheduledNoise, StagedReplayBuffer
from barn_gym.pipeline.plots import write_curve
from barn_gym.pipeline.policy_check import InputReservoir
from barn_gym.pipeline.progress import TensorBoard, bar, log_line
from barn_gym.pipeline.validation import Validator

CHECKPOINT = "checkpoint"
# Seeds of a resumed session's env resets and warm-up draws: fresh, and the same for a given
# stage seed and session count.
RESUME_SEED_STRIDE = 7919


def train_schedule(envs: int, ratio: float) -> tuple[int, int]:
    """(train_freq in vector steps, gradient_steps per training) giving `ratio` gradient steps
    per env step as nearly as whole numbers allow."""
    per_vector_step = ratio * envs
    if per_vector_step >= 1:
        return 1, max(1, round(per_vector_step))
    return max(1, round(1 / per_vector_step)), 1


class StageCallback(BaseCallback):
    def __init__(self, total: int, name: str, curve_path: pathlib.Path, board: TensorBoard, seed: int,
                 noise: ScheduledNoise) -> None:
        super().__init__()
        self.total, self.name, self.curve_path, self.board, self.noise = total, name, curve_path, board, noise
        self.reservoir = InputReservoir(seed)
        self.returns: Array | None = None
        self.rows: list[dict[str, Any]] = []
        self.postfix: dict[str, str] = {}

    def _on_training_start(self) -> None:
        self.bar = bar(self.total, self.name, "step")
        self.bar.update(self.num_timesteps)
        self.returns = np.zeros(self.training_env.num_envs)

    def _on_step(self) -> bool:
        env = self.training_env
        assert isinstance(env, FeatureVecEnv) and self.returns is not None
        if env.last_raw is not None:
            self.reservoir.add(env.last_raw)
        self.noise.progress = self.num_timesteps / self.total
        rewards, dones, infos = self.locals["rewards"], self.locals["dones"], self.locals["infos"]
        self.returns += rewards
        for j in np.flatnonzero(dones):
            self.rows.append(episode_row(self.num_timesteps, float(self.returns[j]), infos[int(j)]))
            log_episode(self.board, self.name, self.rows[-1])
            self.returns[j] = 0.0
        self.bar.update(env.num_envs)
        if self.rows and self.n_calls % 50 == 0:
            recent = self.rows[-50:]
            self.postfix["ret"] = f"{np.mean([r['return'] for r in recent]):.1f}"
            self.bar.set_postfix(**self.postfix)
        return True

    def _on_training_end(self) -> None:
        self.bar.close()
        write_curve(self.rows, self.curve_path)


def episode_row(env_steps: int, episode_return: float, info: dict[str, Any]) -> dict[str, Any]:
    """A finished episode for the learning curve: its return and outcome."""
    row = {"env_steps": env_steps, "return": episode_return}
    for key in ("success", "collision", "timeout", "stuck", "navigation_done", "tracking_error",
                "tracking_error_true", "time"):
        if key in info:
            row[key] = float(info[key])
    return row


def log_episode(board: TensorBoard, name: str, row: dict[str, Any]) -> None:
    board.scalar(f"{name}/episode_return", row["return"], row["env_steps"])
    if "success" in row:
        board.scalar(f"{name}/success", row["success"], row["env_steps"])


def build_model(venv: FeatureVecEnv, settings: Td3Settings, run: RunSettings, seed: int,
                actor_features: int | None = None) -> OverlappedTD3:
    """The stage's TD3; with `actor_features` below the feature vector's width, the actor
    reads that leading part and the critics all of it (AsymmetricTD3Policy)."""
    width = int(np.prod(venv.action_space.shape or (1,)))
    policy: Any = "MlpPolicy"
    policy_kwargs: dict[str, Any] = {"net_arch": list(settings.net)}
    if actor_features is not None and actor_features < venv.features.size:
        policy = AsymmetricTD3Policy
        policy_kwargs["actor_features"] = actor_features
    train_freq, gradient_steps = train_schedule(venv.num_envs, settings.gradient_steps_ratio)
    final = settings.action_noise_final
    noise = ScheduledNoise(settings.action_noise, settings.action_noise if final < 0 else final, width,
                           venv.num_envs, seed, settings.noise_hold)
    return OverlappedTD3(
        policy, venv, learning_rate=settings.learning_rate, buffer_size=settings.buffer_size,
        learning_starts=settings.learning_starts, batch_size=settings.batch_size, tau=settings.tau,
        gamma=settings.gamma, train_freq=(train_freq, "step"), gradient_steps=gradient_steps,
        action_noise=noise, replay_buffer_class=StagedReplayBuffer,
        replay_buffer_kwargs={"n_steps": settings.n_steps, "gamma": settings.gamma, "seed": seed},
        policy_delay=settings.policy_delay, target_policy_noise=settings.target_noise,
        target_noise_clip=settings.target_noise_clip, policy_kwargs=policy_kwargs,
        overlap=run.overlap, warmup=settings.warmup, actor_starts=settings.actor_starts, seed=seed,
        verbose=0, device="cpu")


class StageState:
    """What a stage carries across a checkpoint besides the model and the buffer."""

    def __init__(self) -> None:
        self.sessions = 0
        self.seconds = 0.0       # wall time of the earlier sessions
        self.best: dict[str, float] | None = None
        self.next_validation = 0
        self.checkpoints = 0


def save_checkpoint(out: pathlib.Path, model: OverlappedTD3, callback: StageCallback, state: StageState,
                    validator: Validator | None, session_seconds: float) -> None:
    """Writes out/checkpoint atomically (a new folder renamed over the old one)."""
    assert isinstance(model.replay_buffer, StagedReplayBuffer) and not model.replay_buffer.staged
    assert isinstance(model.action_noise, ScheduledNoise)
    fresh, final, old = out / (CHECKPOINT + ".new"), out / CHECKPOINT, out / (CHECKPOINT + ".old")
    shutil.rmtree(fresh, ignore_errors=True)
    fresh.mkdir()
    model.save(fresh / "model.zip")
    model.save_replay_buffer(fresh / "buffer.pkl")
    state.checkpoints += 1
    extras = {
        "num_timesteps": model.num_timesteps, "n_updates": model._n_updates, "episode_num": model._episode_num,
        "rounds": model.rounds, "noise": model.action_noise.state(),
        "torch_rng": torch.get_rng_state(), "numpy_rng": np.random.get_state(), "python_rng": random.getstate(),
        "rows": callback.rows, "reservoir": (callback.reservoir.rng.bit_generator.state,
                                             callback.reservoir.columns, callback.reservoir.seen),
        "validation": validator.history if validator else [],
        "start_scores": validator.start_scores if validator else None,
        "sessions": state.sessions, "seconds": state.seconds + session_seconds, "best": state.best,
        "next_validation": state.next_validation, "checkpoints": state.checkpoints,
    }
    with open(fresh / "state.pkl", "wb") as f:
        pickle.dump(extras, f)
    if final.exists():
        os.replace(final, old)
    os.replace(fresh, final)
    shutil.rmtree(old, ignore_errors=True)


def load_checkpoint(out: pathlib.Path, model: OverlappedTD3, callback: StageCallback, state: StageState,
                    validator: Validator | None, seed: int) -> None:
    folder = out / CHECKPOINT
    with open(folder / "state.pkl", "rb") as f:
        extras = pickle.load(f)  # noqa: S301 - the stage's own file
    state.sessions = extras["sessions"] + 1
    state.seconds = extras["seconds"]
    state.best = extras["best"]
    state.next_validation = extras["next_validation"]
    state.checkpoints = extras["checkpoints"]
    # New episodes in the envs (the ones in flight were lost), fresh warm-up draws.
    model.set_random_seed(seed + RESUME_SEED_STRIDE * state.sessions)
    model.set_parameters(str(folder / "model.zip"), exact_match=True, device="cpu")
    model.load_replay_buffer(folder / "buffer.pkl")
    buffer = model.replay_buffer
    assert isinstance(buffer, StagedReplayBuffer)
    buffer.cut_episodes()
    model.num_timesteps = extras["num_timesteps"]
    model._n_updates = extras["n_updates"]
    model._episode_num = extras["episode_num"]
    model.rounds = extras["rounds"]
    model.sync_behaviour()
    assert isinstance(model.action_noise, ScheduledNoise)
    model.action_noise.set_state(extras["noise"] if "noise" in extras else {"rng": extras["noise_rng"]})
    model.action_noise.reset()  # the envs start new episodes: held draws are drawn afresh
    torch.set_rng_state(extras["torch_rng"])
    np.random.set_state(extras["numpy_rng"])
    random.setstate(extras["python_rng"])
    callback.rows = extras["rows"]
    rng_state, callback.reservoir.columns, callback.reservoir.seen = extras["reservoir"]
    callback.reservoir.rng.bit_generator.state = rng_state
    if validator is not None:
        validator.history = extras["validation"]
        validator.start_scores = extras.get("start_scores")


# The output layer of an actor started at a setting: its weights scaled by this (the
# state's influence starts small), its bias the setting's pre-activation, the action clipped
# off tanh's asymptotes.
INIT_WEIGHT_SCALE = 0.1
INIT_ACTION_LIMIT = 0.95


def start_actor_at(model: OverlappedTD3, action: list[float]) -> None:
    """The actor (and its target) output `action` in every state, at first (pt's init = fixed,
    rc's init = zero)."""
    layers = [m for m in model.actor.mu if isinstance(m, torch.nn.Linear)]
    last = layers[-1]
    if last.out_features != len(action):
        raise ValueError(f"the fixed setting has {len(action)} values, the actor outputs {last.out_features}")
    with torch.no_grad():
        last.weight.mul_(INIT_WEIGHT_SCALE)
        target = torch.as_tensor(np.clip(action, -INIT_ACTION_LIMIT, INIT_ACTION_LIMIT), dtype=torch.float32)
        last.bias.copy_(torch.atanh(target))
    model.actor_target.load_state_dict(model.actor.state_dict())
    model.sync_behaviour()


def train_td3(name: str, venv: FeatureVecEnv, settings: Td3Settings, run: RunSettings, seed: int,
              out: pathlib.Path, init_from: pathlib.Path | None = None, validator: Validator | None = None,
              export: Callable[[torch.nn.Sequential], bytes] | None = None, resume: bool = False,
              init_action: list[float] | None = None, actor_features: int | None = None,
              ) -> tuple[OverlappedTD3, dict[str, Any], dict[str, Array], bytes | None]:
    """Trains TD3 for settings.steps env steps; writes model.zip (the last weights),
    curve.csv, validation.csv and, with validation and select = best, best_model.zip.
    Returns the model, the throughput report, the recorded raw check inputs and the best
    validated policy's bytes (None without validation or with select = last).
    `actor_features`: the leading part of the features the actor reads (build_model)."""
    total = settings.steps
    model = build_model(venv, settings, run, seed, actor_features)
    if init_from is not None:
        model.set_parameters(str(init_from), exact_match=True, device="cpu")
        model.sync_behaviour()
    if init_action is not None:
        start_actor_at(model, init_action)
    board = TensorBoard(out / "tb")
    assert isinstance(model.action_noise, ScheduledNoise)
    callback = StageCallback(total, name, out / "curve.csv", board, seed, model.action_noise)
    state = StageState()
    resumed = resume and (out / CHECKPOINT / "state.pkl").is_file()
    if resumed:
        load_checkpoint(out, model, callback, state, validator, seed)
        log_line(f"{name}: resumed from its checkpoint at {model.num_timesteps} env steps "
                 f"(session {state.sessions + 1})")
    every, minutes = settings.validate_every, run.checkpoint_minutes
    best_policy: bytes | None = None
    if (out / "best_policy.msgpack").is_file() and resumed:
        best_policy = (out / "best_policy.msgpack").read_bytes()
    start = time.perf_counter()
    last_checkpoint = start
    validation_seconds = 0.0

    def validate(model: OverlappedTD3) -> None:
        nonlocal best_policy, validation_seconds
        assert validator is not None and export is not None
        t = time.perf_counter()
        policy = export(model.actor.mu)
        row = validator(policy, model.num_timesteps)
        validation_seconds += time.perf_counter() - t
        board.scalar(f"{name}/validation_success", row["success"], model.num_timesteps)
        board.scalar(f"{name}/validation_score", row["score"], model.num_timesteps)
        callback.postfix["val"] = f"{row['success']:.2f}/{row['score']:.3f}"
        # The start (the first validation) is kept until a checkpoint beats it by the paired
        # rule; of those that do, the highest score.
        first = state.best is None
        replaces = bool(row["beats_start"]) and (state.best is None or not state.best["beats_start"]
                                                 or row["score"] > state.best["score"])
        if settings.select == "best" and (first or replaces):
            state.best = row
            best_policy = policy
            (out / "best_policy.msgpack").write_bytes(policy)
            model.save(out / "best_model.zip")

    def on_round(model: OverlappedTD3) -> None:
        nonlocal last_checkpoint
        if validator is not None and every > 0 and model.num_timesteps >= state.next_validation:
            validate(model)
            state.next_validation = (model.num_timesteps // every + 1) * every
        now = time.perf_counter()
        if now - last_checkpoint >= minutes * 60:
            save_checkpoint(out, model, callback, state, validator, now - start)
            last_checkpoint = now

    model.on_round = on_round
    try:
        remaining = total - model.num_timesteps
        if remaining > 0:
            model.learn(total_timesteps=remaining, callback=callback, reset_num_timesteps=not resumed,
                        log_interval=None)
        if validator is not None and (not validator.history or validator.history[-1]["env_steps"]
                                      < model.num_timesteps):
            validate(model)  # the last weights are a candidate too
    finally:
        board.close()
    seconds = state.seconds + time.perf_counter() - start
    model.save(out / "model.zip")
    shutil.rmtree(out / CHECKPOINT, ignore_errors=True)  # the stage is done
    report = {
        "env_steps": int(model.num_timesteps), "gradient_steps": int(model._n_updates),
        "seconds": seconds, "env_steps_per_second": model.num_timesteps / seconds,
        "gradient_steps_per_second": model._n_updates / seconds, "envs": venv.num_envs,
        "train_freq_vector_steps": train_schedule(venv.num_envs, settings.gradient_steps_ratio)[0],
        "gradient_steps_per_train": model.gradient_steps,
        "episodes": len(callback.rows), "torch_threads": torch.get_num_threads(), "overlap": model.overlap,
        "sessions": state.sessions + 1, "checkpoints": state.checkpoints,
        "validation_seconds_this_session": validation_seconds,
        "validations": len(validator.history) if validator else 0,
        "selected": (state.best if settings.select == "best" and state.best is not None else None),
    }
    return model, report, callback.reservoir.arrays(), best_policy
