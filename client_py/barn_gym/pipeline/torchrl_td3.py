"""TD3 with torchrl's parts for the pt stage (`[pt] algo = "torchrl"`): the actor and twin
critics as TensorDict modules, torchrl's TD3Loss (target policy smoothing, delayed actor
updates through `policy_delay`), SoftUpdate target networks and a LazyTensorStorage replay
buffer; the env is the same feature-vector VecEnv the SB3 stages use, so the exported
policy (the actor MLP) and its check are shared."""

from __future__ import annotations

import pathlib
import time
from typing import Any

import numpy as np
import torch
from tensordict import TensorDict
from tensordict.nn import TensorDictModule
from torch import nn
from torchrl.data import Bounded, LazyTensorStorage, ReplayBuffer
from torchrl.modules import ValueOperator
from torchrl.objectives import SoftUpdate, TD3Loss, ValueEstimators

from barn_gym._types import Array
from barn_gym.pipeline.config import Td3Settings
from barn_gym.pipeline.features import FeatureVecEnv
from barn_gym.pipeline.plots import write_curve
from barn_gym.pipeline.policy_check import InputReservoir
from barn_gym.pipeline.progress import TensorBoard, bar
from barn_gym.pipeline.td3_stage import episode_row, log_episode


def mlp(sizes: list[int], out_activation: type[nn.Module] | None) -> nn.Sequential:
    layers: list[nn.Module] = []
    for i, (a, b) in enumerate(zip(sizes, sizes[1:], strict=False)):
        layers.append(nn.Linear(a, b))
        if i < len(sizes) - 2:
            layers.append(nn.ReLU())
    if out_activation is not None:
        layers.append(out_activation())
    return nn.Sequential(*layers)


class _Critic(nn.Module):
    def __init__(self, n_obs: int, n_act: int, net: list[int]) -> None:
        super().__init__()
        self.q = mlp([n_obs + n_act, *net, 1], None)

    def forward(self, observation: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        return self.q(torch.cat([observation, action], -1))


def train_torchrl_td3(name: str, venv: FeatureVecEnv, settings: Td3Settings, seed: int,
                      out: pathlib.Path) -> tuple[nn.Sequential, dict[str, Any], dict[str, Array]]:
    """Trains for settings.steps env steps; returns the actor MLP (observation features ->
    action in [-1, 1]), the throughput report and the recorded raw check inputs."""
    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    n_envs = venv.num_envs
    n_obs = int(venv.observation_space.shape[0])  # type: ignore[index]
    n_act = int(np.prod(venv.action_space.shape or (1,)))
    actor_net = mlp([n_obs, *settings.net, n_act], nn.Tanh)
    actor = TensorDictModule(actor_net, in_keys=["observation"], out_keys=["action"])
    critic = ValueOperator(_Critic(n_obs, n_act, list(settings.net)), in_keys=["observation", "action"])
    spec = Bounded(-torch.ones(n_act), torch.ones(n_act), (n_act,))
    loss = TD3Loss(actor, critic, action_spec=spec, num_qvalue_nets=2, policy_noise=settings.target_noise,
                   noise_clip=settings.target_noise_clip, loss_function="l2", separate_losses=True)
    loss.make_value_estimator(ValueEstimators.TD0, gamma=settings.gamma)
    target = SoftUpdate(loss, tau=settings.tau)
    actor_optim = torch.optim.Adam(loss.actor_network_params.flatten_keys().values(), lr=settings.learning_rate)
    critic_optim = torch.optim.Adam(loss.qvalue_network_params.flatten_keys().values(), lr=settings.learning_rate)
    buffer = ReplayBuffer(storage=LazyTensorStorage(settings.buffer_size), batch_size=settings.batch_size)
    board = TensorBoard(out / "tb")
    progress = bar(settings.steps, name, "step")
    ratio = settings.gradient_steps_ratio
    venv.seed(seed)
    obs = venv.reset()
    assert isinstance(obs, np.ndarray)
    returns = np.zeros(n_envs)
    rows: list[dict[str, Any]] = []
    reservoir = InputReservoir(seed)
    steps = updates = 0
    owed = 0.0
    start = time.perf_counter()
    while steps < settings.steps:
        if venv.last_raw is not None:
            reservoir.add(venv.last_raw)
        if steps < settings.learning_starts:
            action = rng.uniform(-1, 1, (n_envs, n_act)).astype(np.float32)
        else:
            with torch.no_grad():
                action = actor_net(torch.from_numpy(obs)).numpy()
            noise = rng.normal(0, settings.action_noise, action.shape)
            action = np.clip(action + noise, -1, 1).astype(np.float32)
        next_obs, reward, done, infos = venv.step(action)
        assert isinstance(next_obs, np.ndarray)
        stored_next = next_obs.copy()
        terminated = np.zeros(n_envs, bool)
        for ended in np.flatnonzero(done):
            j = int(ended)
            info = infos[j]
            stored_next[j] = info["terminal_observation"]
            terminated[j] = not info.get("TimeLimit.truncated", False)
            rows.append(episode_row(steps + n_envs, float(returns[j] + reward[j]), info))
            log_episode(board, name, rows[-1])
        returns = np.where(done, 0.0, returns + reward)
        buffer.extend(TensorDict({
            "observation": torch.from_numpy(obs), "action": torch.from_numpy(action),
            "next": {"observation": torch.from_numpy(stored_next),
                     "reward": torch.from_numpy(reward.astype(np.float32)).unsqueeze(-1),
                     "done": torch.from_numpy(terminated).unsqueeze(-1),
                     "terminated": torch.from_numpy(terminated).unsqueeze(-1)}}, batch_size=[n_envs]))
        obs = next_obs
        steps += n_envs
        progress.update(n_envs)
        if steps >= settings.learning_starts and len(buffer) >= settings.batch_size:
            owed += ratio * n_envs
            while owed >= 1:
                owed -= 1
                batch = buffer.sample()
                losses = loss(batch)
                critic_optim.zero_grad()
                losses["loss_qvalue"].backward()
                critic_optim.step()
                updates += 1
                if updates % settings.policy_delay == 0:
                    actor_optim.zero_grad()
                    loss(batch)["loss_actor"].backward()
                    actor_optim.step()
                    target.step()
                if updates % 100 == 0:
                    board.scalar(f"{name}/loss_qvalue", losses["loss_qvalue"].item(), steps)
    seconds = time.perf_counter() - start
    progress.close()
    board.close()
    write_curve(rows, out / "curve.csv")
    torch.save({"actor": actor_net.state_dict(), "loss_module": loss.state_dict()}, out / "torchrl_td3.pt")
    report = {"env_steps": steps, "gradient_steps": updates, "seconds": seconds,
              "env_steps_per_second": steps / seconds, "gradient_steps_per_second": updates / seconds,
              "envs": n_envs, "episodes": len(rows), "torch_threads": torch.get_num_threads()}
    return actor_net.eval(), report, reservoir.arrays()
