"""The pipeline's TD3 learner: stable-baselines3's TD3 with what the stages need on top.

- **n-step returns** (ros_jackal's APPLR configs use n = 4): the replay buffer forms
  r_t + γ r_t+1 + … + γ^(m-1) r_t+m-1 at sampling time, m ≤ n, stopping at the end of an
  episode (terminated or truncated) and at the newest transition, with the bootstrap
  discounted by γ^m (SB3's TD3 reads the per-sample discount). These are the sums of SB3's
  own NStepReplayBuffer (a test holds them equal); this buffer samples with its own generator
  instead of NumPy's global one, which the learner's thread would share with the process.
- **An exploration-noise schedule**: Gaussian noise whose std decays linearly over the stage
  (APPLR's 0.2 → 0.05), drawn from the stage's own generator; a draw may be held for
  several steps of an env (`noise_hold`), so that a tuner explores a setting for long
  enough to change the run's outcome rather than jittering around its mean every second.
- **Collection overlapped with learning**: each round of gradient steps runs in a thread
  while the envs step (the server's workers are other processes; the learner is torch on
  this one). The envs act with a copy of the actor taken when the round started (one
  round behind), and the transitions they bring wait outside the buffer until the round is
  over, so that every round trains on a fixed buffer: a run is the same for a given seed
  whatever the threads' timing.
- **Warm-up by the policy** (pt2 starts from pt's weights): the first `learning_starts`
  steps act with the policy and its noise instead of uniform random actions.
- **A hook at every round boundary** (learner idle, buffer complete): checkpoints and the
  validation runs happen there.
"""

from __future__ import annotations

import copy
import threading
from collections.abc import Callable
from typing import Any

import numpy as np
import torch
from gymnasium import spaces
from stable_baselines3 import TD3
from stable_baselines3.common.buffers import ReplayBuffer
from stable_baselines3.common.logger import Logger
from stable_baselines3.common.noise import VectorizedActionNoise
from stable_baselines3.common.type_aliases import ReplayBufferSamples
from stable_baselines3.common.vec_env import VecNormalize


class StagedReplayBuffer(ReplayBuffer):
    """SB3's replay buffer with n-step sampling, its own random generator, and staging:
    while frozen (a round trains on it), added transitions are held and enter at thaw()."""

    def __init__(self, *args: Any, n_steps: int = 1, gamma: float = 0.99, seed: int = 0, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        if n_steps < 1:
            raise ValueError(f"n_steps must be >= 1, got {n_steps}")
        if self.optimize_memory_usage:
            raise ValueError("StagedReplayBuffer does not support optimize_memory_usage")
        self.n_steps = n_steps
        self.gamma = gamma
        self.rng = np.random.default_rng(seed)
        self.frozen = False
        self.staged: list[tuple[Any, ...]] = []

    def add(self, *args: Any, **kwargs: Any) -> None:
        if self.frozen:
            self.staged.append(copy.deepcopy((args, kwargs)))
        else:
            super().add(*args, **kwargs)

    def freeze(self) -> None:
        self.frozen = True

    def thaw(self) -> None:
        self.frozen = False
        staged, self.staged = self.staged, []
        for args, kwargs in staged:
            super().add(*args, **kwargs)

    def cut_episodes(self) -> None:
        """Marks the newest transition of every env as the end of its episode (truncated):
        after a resume the envs start new episodes, which no n-step return may run into."""
        if self.size() == 0:
            return
        last = (self.pos - 1) % self.buffer_size
        self.timeouts[last] = np.logical_or(self.timeouts[last], np.logical_not(self.dones[last]))

    def sample(self, batch_size: int, env: VecNormalize | None = None) -> ReplayBufferSamples:
        upper = self.buffer_size if self.full else self.pos
        if upper == 0:
            raise ValueError("sampling from an empty replay buffer")
        rows = self.rng.integers(0, upper, size=batch_size)
        columns = self.rng.integers(0, self.n_envs, size=batch_size)
        return self._n_step_samples(rows, columns, env)

    def _n_step_samples(self, rows: np.ndarray, columns: np.ndarray,
                        env: VecNormalize | None) -> ReplayBufferSamples:
        n = self.n_steps
        newest = (self.pos - 1) % self.buffer_size
        offsets = np.arange(n)
        ahead = (rows[:, None] + offsets[None, :]) % self.buffer_size            # (batch, n)
        ended = np.logical_or(self.dones[ahead, columns[:, None]] > 0,
                              self.timeouts[ahead, columns[:, None]] > 0)
        ended |= ahead == newest          # nothing was stored after the newest transition
        ended[:, -1] = True               # at most n rewards
        last = ended.argmax(axis=1)       # the first transition that ends the sum
        used = offsets[None, :] <= last[:, None]
        rewards = self._normalize_reward(self.rewards[ahead, columns[:, None]], env)
        discounts = (self.gamma ** offsets).astype(np.float32)
        returns = (rewards * discounts[None, :] * used).sum(axis=1, keepdims=True)
        end = ahead[np.arange(len(rows)), last]
        done = self.dones[end, columns] * (1.0 - self.timeouts[end, columns])
        bootstrap = (self.gamma ** (last + 1)).astype(np.float32)[:, None]
        observations = self._normalize_obs(self.observations[rows, columns], env)
        next_observations = self._normalize_obs(self.next_observations[end, columns], env)
        assert isinstance(observations, np.ndarray) and isinstance(next_observations, np.ndarray)
        return ReplayBufferSamples(
            observations=self.to_torch(observations),
            actions=self.to_torch(self.actions[rows, columns]),
            next_observations=self.to_torch(next_observations),
            dones=self.to_torch(done.reshape(-1, 1)),
            rewards=self.to_torch(returns.astype(np.float32)),
            discounts=self.to_torch(bootstrap),
        )


class ScheduledNoise(VectorizedActionNoise):
    """Gaussian exploration noise for n_envs envs whose std goes linearly from `start` to
    `final` as `progress` (0 at the stage's start, 1 at its end) advances; its own
    generator (SB3's vectorised noise would copy one generator per env, giving every env
    the same draws). With `hold` > 1 each env keeps its draw (a unit normal, scaled by the
    std of the moment) for `hold` steps, and draws afresh when its episode ends (SB3 resets
    the noise of an env whose episode ended)."""

    def __init__(self, start: float, final: float, width: int, n_envs: int, seed: int, hold: int = 1) -> None:
        if hold < 1:
            raise ValueError(f"hold must be >= 1, got {hold}")
        self.start, self.final, self.width = float(start), float(final), int(width)
        self.n_envs = int(n_envs)
        self.rng = np.random.default_rng(seed)
        self.progress = 0.0
        self.hold = int(hold)
        self.held = np.zeros((self.n_envs, self.width))  # each env's unit draw
        self.age = np.full(self.n_envs, self.hold)        # steps it has acted; at hold: drawn afresh

    @property
    def sigma(self) -> float:
        p = min(max(self.progress, 0.0), 1.0)
        return self.start + (self.final - self.start) * p

    def __call__(self) -> np.ndarray:
        if self.hold == 1:
            return self.rng.normal(0.0, self.sigma, size=(self.n_envs, self.width))
        fresh = self.age >= self.hold
        if fresh.any():
            self.held[fresh] = self.rng.standard_normal((int(fresh.sum()), self.width))
            self.age[fresh] = 0
        self.age += 1
        return self.sigma * self.held

    def reset(self, indices: Any = None) -> None:
        """The envs' next step draws afresh (their episodes ended)."""
        if indices is None:
            self.age[:] = self.hold
        else:
            self.age[np.asarray(indices, dtype=int)] = self.hold

    def state(self) -> dict[str, Any]:
        """What a checkpoint keeps: the generator and the held draws."""
        return {"rng": self.rng.bit_generator.state, "held": self.held.copy(), "age": self.age.copy()}

    def set_state(self, state: dict[str, Any]) -> None:
        self.rng.bit_generator.state = state["rng"]
        if "held" in state:
            self.held, self.age = np.array(state["held"]), np.array(state["age"])

    def __repr__(self) -> str:
        return f"ScheduledNoise({self.start} -> {self.final}, sigma={self.sigma:.3f})"


RoundHook = Callable[["OverlappedTD3"], None]


class OverlappedTD3(TD3):
    """TD3 whose gradient steps run while the envs step (see the module docstring)."""

    def __init__(self, *args: Any, overlap: bool = True, warmup: str = "random", actor_starts: int = 0,
                 on_round: RoundHook | None = None, **kwargs: Any) -> None:
        if warmup not in ("random", "policy"):
            raise ValueError(f"warmup must be random or policy, got {warmup!r}")
        if actor_starts < 0:
            raise ValueError(f"actor_starts must be >= 0, got {actor_starts}")
        self.overlap = overlap
        self.warmup = warmup
        self.actor_starts = actor_starts
        self.on_round = on_round
        self._thread: threading.Thread | None = None
        self._thread_error: BaseException | None = None
        self._behaviour: torch.nn.Module | None = None
        self.rounds = 0
        super().__init__(*args, **kwargs)
        if self.tensorboard_log is None:
            # Without a logger of its own, every learn() makes an empty SB3-<date> folder in the
            # temp dir (SB3's configure_logger); the stages write their own TensorBoard events.
            self.set_logger(Logger(folder=None, output_formats=[]))

    def _setup_model(self) -> None:
        super()._setup_model()
        self.sync_behaviour()

    def _excluded_save_params(self) -> list[str]:
        # The round's thread, the hook (a closure over the stage) and the acting copy (the
        # actor's weights again) are not part of a saved model.
        return [*super()._excluded_save_params(), "_thread", "_thread_error", "_behaviour", "on_round"]

    def sync_behaviour(self) -> None:
        """The acting copy of the actor takes the learner's current weights."""
        if self._behaviour is None:
            self._behaviour = copy.deepcopy(self.actor).eval()
        else:
            self._behaviour.load_state_dict(self.actor.state_dict())
        for p in self._behaviour.parameters():
            p.requires_grad_(False)

    def predict(self, observation: Any, state: Any = None, episode_start: Any = None,
                deterministic: bool = False) -> tuple[np.ndarray, Any]:
        """The behaviour copy's action (what the envs act on); the learner's actor may be in
        the middle of a round."""
        assert self._behaviour is not None
        obs, vectorized = self.policy.obs_to_tensor(observation)
        with torch.no_grad():
            actions = self._behaviour(obs).cpu().numpy()
        assert isinstance(self.action_space, spaces.Box)
        actions = actions.reshape((-1, *self.action_space.shape))
        actions = self.policy.unscale_action(actions)
        if not vectorized:
            actions = actions.squeeze(axis=0)
        return actions, state

    def _sample_action(self, learning_starts: int, action_noise: Any = None,
                       n_envs: int = 1) -> tuple[np.ndarray, np.ndarray]:
        if self.warmup == "policy":
            learning_starts = 0  # the policy (and its noise) acts from the first step
        return super()._sample_action(learning_starts, action_noise, n_envs)

    def train(self, gradient_steps: int, batch_size: int = 100) -> None:
        self.finish_round()
        if not self.overlap:
            self._train_steps(gradient_steps, batch_size)
            self.sync_behaviour()
            return
        buffer = self.replay_buffer
        assert isinstance(buffer, StagedReplayBuffer)
        buffer.freeze()
        self._thread = threading.Thread(target=self._train_round, args=(gradient_steps, batch_size),
                                        name="td3-learner", daemon=True)
        self._thread.start()

    def _train_round(self, gradient_steps: int, batch_size: int) -> None:
        try:
            self._train_steps(gradient_steps, batch_size)
        except BaseException as error:  # re-raised in the main thread at the round's end
            self._thread_error = error

    def _train_steps(self, gradient_steps: int, batch_size: int) -> None:
        """TD3's gradient steps; the first `actor_starts` of the stage train the critics
        alone (the actor's parameters take no gradient: its updates are no-ops), so that a
        good starting policy is judged by a trained critic before it moves."""
        critic_only = max(0, min(gradient_steps, self.actor_starts - self._n_updates))
        if critic_only:
            parameters = list(self.actor.parameters())
            for p in parameters:
                p.requires_grad_(False)
            try:
                TD3.train(self, critic_only, batch_size)
            finally:
                for p in parameters:
                    p.requires_grad_(True)
        if gradient_steps > critic_only:
            TD3.train(self, gradient_steps - critic_only, batch_size)

    def finish_round(self) -> None:
        """Waits for the running round, lets the staged transitions in, updates the acting
        copy and runs the round hook."""
        if self._thread is not None:
            self._thread.join()
            self._thread = None
            if self._thread_error is not None:
                error, self._thread_error = self._thread_error, None
                raise RuntimeError(f"the learner failed: {error}") from error
            buffer = self.replay_buffer
            assert isinstance(buffer, StagedReplayBuffer)
            buffer.thaw()
            self.sync_behaviour()
        self.rounds += 1
        if self.on_round is not None:
            self.on_round(self)

    def learn(self, *args: Any, **kwargs: Any) -> OverlappedTD3:
        try:
            super().learn(*args, **kwargs)
        finally:
            if self._thread is not None:
                self._thread.join()
                self._thread = None
                buffer = self.replay_buffer
                assert isinstance(buffer, StagedReplayBuffer)
                buffer.thaw()
                self.sync_behaviour()
        if self._thread_error is not None:
            error, self._thread_error = self._thread_error, None
            raise RuntimeError(f"the learner failed: {error}") from error
        return self
