"""stable-baselines3's VecEnv over the server-backed vector env.

SB3 wants same-step autoreset with the last observation of an ended episode in
infos[i]["terminal_observation"] and infos[i]["TimeLimit.truncated"] set when the episode
was cut off rather than ended: exactly what the SAME_STEP vector env provides, reshaped
into SB3's list of per-env info dicts.

    from barn_gym.sb3 import make_sb3_vec_env
    venv = make_sb3_vec_env("barn_gym/Tuning-v0", n_envs=8, world_set="gen:0:50")
    TD3("MultiInputPolicy", venv).learn(10_000)
"""

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env.base_vec_env import VecEnv

from barn_gym.env import info_row
from barn_gym.vector_env import BarnVectorEnv


class BarnSB3VecEnv(VecEnv):
    def __init__(self, venv):
        if not isinstance(venv, BarnVectorEnv):
            raise TypeError(f"BarnSB3VecEnv wraps a barn_gym vector env, got {type(venv).__name__}")
        self.venv = venv
        self._actions = None
        super().__init__(venv.num_envs, venv.single_observation_space, venv.single_action_space)

    def reset(self):
        seeds = None if all(s is None for s in self._seeds) else list(self._seeds)
        # Only world_index is a per-env reset option; envs without one take a random world.
        options = None
        if any(o for o in self._options):
            worlds = [o.get("world_index") for o in self._options]
            if all(w is not None for w in worlds):
                options = {"world_index": worlds}
        obs, _ = self.venv.reset(seed=seeds, options=options)
        self._reset_seeds()
        self._reset_options()
        return obs

    def step_async(self, actions):
        self._actions = np.asarray(actions)

    def step_wait(self):
        obs, reward, terminated, truncated, infos = self.venv.step(self._actions)
        done = terminated | truncated
        step_info = infos.get("final_info", {})
        per_env = []
        for j in range(self.num_envs):
            if done[j]:
                info = info_row({k: v for k, v in step_info.items() if not k.startswith("_")}, j)
                if not info.get("episode_lost"):
                    info.pop("episode_lost", None)
                info["terminal_observation"] = infos["final_obs"][j]
                info["TimeLimit.truncated"] = bool(truncated[j] and not terminated[j])
            else:
                info = info_row({k: v for k, v in infos.items()
                                 if not k.startswith("_") and k not in ("final_obs", "final_info")}, j)
            per_env.append(info)
        return obs, reward.astype(np.float32), done, per_env

    def close(self):
        self.venv.close()

    def get_images(self):
        return list(self.venv.render() or [None] * self.num_envs)

    def _indices(self, indices):
        if indices is None:
            return list(range(self.num_envs))
        if isinstance(indices, int):
            return [indices]
        return list(indices)

    def get_attr(self, attr_name, indices=None):
        # The batch is one object: every env shares its attributes.
        return [getattr(self.venv, attr_name) for _ in self._indices(indices)]

    def set_attr(self, attr_name, value, indices=None):
        setattr(self.venv, attr_name, value)

    def env_method(self, method_name, *method_args, indices=None, **method_kwargs):
        method = getattr(self.venv, method_name)
        return [method(*method_args, **method_kwargs) for _ in self._indices(indices)]

    def env_is_wrapped(self, wrapper_class, indices=None):
        return [False for _ in self._indices(indices)]


def make_sb3_vec_env(env_id, n_envs=1, **kwargs):
    """gymnasium.make_vec(env_id, num_envs=n_envs, **kwargs) as an SB3 VecEnv."""
    venv = gym.make_vec(env_id, num_envs=n_envs, **kwargs)
    return BarnSB3VecEnv(venv.unwrapped if hasattr(venv, "unwrapped") else venv)
