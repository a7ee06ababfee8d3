"""The Python client's throughput: a plain loop over gymnasium.make_vec beside the raw
protocol (the figures of server_bench.py, measured again here in the same run), and
stable-baselines3 TD3 training steps/s with the split between env and learner.

    .venv/bin/python benchmarks/client_bench.py [--out benchmarks/results/LABEL/client_bench.txt]

Both loops step zero actions (taken in turn, five runs each, so that both see the
same machine noise) and reset ended envs (the raw loop with a masked reset, the
vector env by its SAME_STEP autoreset), so they do the same server work; the difference
is the client: validation, decoding into gymnasium's structures, final obs and info.
"""

import argparse
import pathlib
import statistics
import sys
import time

import gymnasium as gym
import numpy as np
import torch
from stable_baselines3 import TD3
from stable_baselines3.common.noise import NormalActionNoise
from stable_baselines3.common.vec_env import VecEnvWrapper

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "python"))
from barn_raw_client import Client, Server, array  # noqa: E402
from bench_report import emit  # noqa: E402

import barn_gym  # noqa: E402,F401  (registers the ids)
from barn_gym.sb3 import BarnSB3VecEnv  # noqa: E402

FACES = {"tuning": ("barn_gym/Tuning-v0", 4), "compensation": ("barn_gym/Compensation-v0", 2)}
BATCHES = [1, 16, 64]
STEP_BUDGET = {"tuning": 160, "compensation": 2000}  # env-steps per timed run


def steps_for(face, batch):
    return max(5, STEP_BUDGET[face] // batch)


def raw_loop(client, face, batch):
    """A run() over the raw protocol: steps, masked resets of the ended envs."""
    width = FACES[face][1]
    group = client.ok(op="make", face=face, count=batch)["group"]
    client.ok(op="reset", group=group, seeds=[2 + j for j in range(batch)])  # as make_vec's seed=2
    action = array(np.zeros((batch, width), np.float32))
    steps = steps_for(face, batch)

    def run():
        t, cpu = time.perf_counter(), time.process_time()
        for _ in range(steps):
            client.step_resetting_ended(group, action)
        return batch * steps / (time.perf_counter() - t), (time.process_time() - cpu) / steps

    return run, lambda: client.ok(op="close", group=group)


def vector_loop(endpoint, face, batch):
    """A run() over gymnasium.make_vec: a plain Python step loop."""
    env_id, width = FACES[face]
    venv = gym.make_vec(env_id, num_envs=batch, address=endpoint)
    venv.reset(seed=2)
    actions = np.zeros((batch, width), np.float32)
    steps = steps_for(face, batch)

    def run():
        t, cpu = time.perf_counter(), time.process_time()
        for _ in range(steps):
            venv.step(actions)
        return batch * steps / (time.perf_counter() - t), (time.process_time() - cpu) / steps

    return run, venv.close


def paired_rates(client, endpoint, face, batch, repeats=5):
    """Medians of raw and make_vec runs taken in turn, so that both see the same noise:
    (raw env-steps/s, make_vec env-steps/s, raw client CPU s/step, make_vec client CPU s/step)."""
    raw, close_raw = raw_loop(client, face, batch)
    vec, close_vec = vector_loop(endpoint, face, batch)
    raw_runs, vec_runs = [], []
    for _ in range(repeats):
        raw_runs.append(raw())
        vec_runs.append(vec())
    close_raw()
    close_vec()
    median = statistics.median
    return (median(r for r, _ in raw_runs), median(r for r, _ in vec_runs),
            median(c for _, c in raw_runs), median(c for _, c in vec_runs))


def render_rate(endpoint, batch, frames=60):
    """Frames/s of venv.render() (batch frames per call) on a stepped compensation env."""
    venv = gym.make_vec("barn_gym/Compensation-v0", num_envs=batch, address=endpoint,
                        render_mode="rgb_array")
    venv.reset(seed=1)
    venv.step(np.zeros((batch, 2), np.float32))
    calls = max(3, frames // batch)
    t = time.perf_counter()
    for _ in range(calls):
        shown = venv.render()
    rate = calls * batch / (time.perf_counter() - t)
    venv.close()
    return rate, shown[0].shape


class TimedVecEnv(VecEnvWrapper):
    """Accumulates the wall time SB3 spends inside the env (reset and step)."""

    def __init__(self, venv):
        super().__init__(venv)
        self.env_seconds = 0.0

    def reset(self):
        t = time.perf_counter()
        obs = self.venv.reset()
        self.env_seconds += time.perf_counter() - t
        return obs

    def step_wait(self):
        t = time.perf_counter()
        result = self.venv.step_wait()
        self.env_seconds += time.perf_counter() - t
        return result


def td3_figures(endpoint, face, total_steps, learning_starts):
    env_id, width = FACES[face]
    venv = TimedVecEnv(BarnSB3VecEnv(gym.make_vec(env_id, num_envs=1, address=endpoint)))
    model = TD3("MultiInputPolicy", venv, learning_starts=learning_starts, batch_size=256,
                train_freq=1, gradient_steps=1, seed=0,
                action_noise=NormalActionNoise(np.zeros(width), 0.1 * np.ones(width)))
    t = time.perf_counter()
    model.learn(total_timesteps=total_steps)
    wall = time.perf_counter() - t
    env = venv.env_seconds
    venv.close()
    return {"steps_per_s": total_steps / wall, "wall": wall, "env": env, "learner": wall - env}


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--out")
    parser.add_argument("--td3-steps", type=int, default=2000)
    parser.add_argument("--td3-learning-starts", type=int, default=500)
    args = parser.parse_args()
    lines = ["env-steps/s, medians of 5 timed runs each, raw and make_vec taken in turn; zero actions,",
             "ended envs reset (raw: masked reset; make_vec: SAME_STEP autoreset);",
             "client overhead = raw rate / make_vec rate - 1 (wall, noisy: the client shares the 2 cores",
             "with the server); client CPU = this process's CPU time per step (ms), raw / make_vec:",
             "the client's own work, which the machine's noise hardly moves", ""]
    lines.append(f"{'face':<13} {'batch':>5} {'workers':>7} {'raw':>8} {'make_vec':>9} {'overhead':>9}"
                 f" {'client CPU ms/step':>19}")
    for workers in (1, 2):
        with Server(workers=workers) as server:
            client = Client(server.endpoint)
            for face in FACES:
                for batch in BATCHES:
                    raw, vec, raw_cpu, vec_cpu = paired_rates(client, server.endpoint, face, batch)
                    lines.append(f"{face:<13} {batch:>5} {workers:>7} {raw:>8.0f} {vec:>9.0f} "
                                 f"{100 * (raw / vec - 1):>8.1f}% {1e3 * raw_cpu:>9.2f} / {1e3 * vec_cpu:.2f}")
                    print(lines[-1], flush=True)
            if workers == 2:
                lines.append("")
                for batch in (1, 16):
                    rate, shape = render_rate(server.endpoint, batch)
                    lines.append(f"render_mode='rgb_array', {batch} env(s) per render(): "
                                 f"{rate:.0f} frames/s of {shape[1]}x{shape[0]} px")
                    print(lines[-1], flush=True)
            client.close()
            server.stop()
    lines += ["", f"SB3 TD3 MultiInputPolicy, 1 env, {args.td3_steps} steps "
              f"({args.td3_learning_starts} random, then one gradient step of batch 256 per env step),",
              f"torch {torch.__version__} on {torch.get_num_threads()} CPU threads, server with 1 worker:",
              f"{'face':<13} {'steps/s':>8} {'wall s':>7} {'env s':>6} {'learner s':>9} {'env share':>9}"]
    with Server(workers=1) as server:
        for face in FACES:
            f = td3_figures(server.endpoint, face, args.td3_steps, args.td3_learning_starts)
            lines.append(f"{face:<13} {f['steps_per_s']:>8.1f} {f['wall']:>7.1f} {f['env']:>6.1f} "
                         f"{f['learner']:>9.1f} {100 * f['env'] / f['wall']:>8.0f}%")
            print(lines[-1], flush=True)
        server.stop()
    emit(lines, args.out)


if __name__ == "__main__":
    main()
