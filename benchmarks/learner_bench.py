#!/usr/bin/env python3
"""What one TD3 gradient step costs here (issue 35 item 5), on the pt stage's shapes
(configs/paper.toml: a 32-d state, 4-d action, 128 x 128 networks, batch 256, policy delay 2,
target noise 0.2 clipped at 0.5), each learner drawing its minibatches from the same 20,000
stored transitions:

- `pipeline`: barn-train's learner (barn_gym.pipeline.learner.OverlappedTD3 without the
  overlap, its n-step buffer at n = 4): what the stages run today;
- `sb3`: stable-baselines3's TD3 with its own one-step buffer (the arithmetic the pipeline
  keeps);
- `torch`: the same update (SB3's networks, losses and Polyak step) written as one function
  on tensors held in memory, eager, and `torch.compile`d: what PyTorch costs without SB3's
  per-step bookkeeping;
- `sbx`: sbx-rl's TD3 (SB3's API on JAX, the update jit-compiled and looped in XLA), when
  sbx is importable (`pip install sbx-rl`; not a barn-gym dependency).

  .venv/bin/python benchmarks/learner_bench.py [--steps 500] [--rounds 5] [--threads 1] [--out FILE]

Each figure is the median over rounds of a round's wall time per gradient step, after one
warm-up round (compilation). barn-train's learner is timed twice, first and last, so that a
drift of the machine over the run shows. `--threads` is torch's intra-op thread count and
XLA's (barn-train's run.torch_threads is 1: the learner shares the cores with the env
workers). Run it on an otherwise idle machine."""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import time
from collections.abc import Callable

import numpy as np

sys.path.insert(0, str(__import__("pathlib").Path(__file__).resolve().parent))
from bench_report import emit  # noqa: E402

STATE, ACTION, NET, BATCH, STORED = 32, 4, [128, 128], 256, 20000
GAMMA, TAU, LR, DELAY, TARGET_NOISE, NOISE_CLIP = 0.99, 0.005, 3e-4, 2, 0.2, 0.5


def transitions(seed: int = 0) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    return {"obs": rng.normal(size=(STORED, STATE)).astype(np.float32),
            "next_obs": rng.normal(size=(STORED, STATE)).astype(np.float32),
            "action": rng.uniform(-1, 1, (STORED, ACTION)).astype(np.float32),
            "reward": rng.normal(size=STORED).astype(np.float32),
            "done": (rng.uniform(size=STORED) < 0.1).astype(np.float32)}


def env():
    import gymnasium as gym

    class Stub(gym.Env):
        observation_space = gym.spaces.Box(-np.inf, np.inf, (STATE,), np.float32)
        action_space = gym.spaces.Box(-1.0, 1.0, (ACTION,), np.float32)

        def reset(self, *, seed=None, options=None):
            return np.zeros(STATE, np.float32), {}

        def step(self, action):
            return np.zeros(STATE, np.float32), 0.0, False, False, {}

    return Stub()


def fill(buffer, data: dict[str, np.ndarray]) -> None:
    buffer.observations[:STORED, 0] = data["obs"]
    buffer.next_observations[:STORED, 0] = data["next_obs"]
    buffer.actions[:STORED, 0] = data["action"]
    buffer.rewards[:STORED, 0] = data["reward"]
    buffer.dones[:STORED, 0] = data["done"]
    buffer.pos, buffer.full = STORED, False


def timed(step_round: Callable[[], None], steps: int, rounds: int) -> float:
    """Median ms per gradient step over `rounds` rounds of `steps`, after a warm-up round."""
    step_round()
    per_step = []
    for _ in range(rounds):
        t = time.perf_counter()
        step_round()
        per_step.append(1e3 * (time.perf_counter() - t) / steps)
    return statistics.median(per_step)


def sb3_model(kind: str):
    from stable_baselines3 import TD3

    kwargs = dict(learning_rate=LR, buffer_size=STORED + 10, learning_starts=0, batch_size=BATCH, tau=TAU,
                  gamma=GAMMA, policy_delay=DELAY, target_policy_noise=TARGET_NOISE, target_noise_clip=NOISE_CLIP,
                  policy_kwargs={"net_arch": NET}, seed=0, device="cpu", verbose=0)
    if kind == "pipeline":
        from barn_gym.pipeline.learner import OverlappedTD3, StagedReplayBuffer

        return OverlappedTD3("MlpPolicy", env(), replay_buffer_class=StagedReplayBuffer,
                             replay_buffer_kwargs={"n_steps": 4, "gamma": GAMMA, "seed": 0}, overlap=False, **kwargs)
    return TD3("MlpPolicy", env(), **kwargs)


def bench_sb3(kind: str, data: dict[str, np.ndarray], steps: int, rounds: int) -> float:
    model = sb3_model(kind)
    fill(model.replay_buffer, data)
    model._logger = __import__("stable_baselines3.common.logger", fromlist=["configure"]).configure(None, [])

    def step_round() -> None:
        if kind == "pipeline":
            model._train_steps(steps, BATCH)
        else:
            model.train(steps, BATCH)
    return timed(step_round, steps, rounds)


def torch_update(compiled: bool, data: dict[str, np.ndarray], steps: int, rounds: int) -> float:
    """SB3's TD3 update (critic: both Q's MSE to the smoothed clipped double-Q target; actor
    every DELAY steps: -Q1 of its action; Polyak step of the targets after the actor's) on
    SB3's own networks, as one function of a minibatch."""
    import torch
    import torch.nn.functional as F

    model = sb3_model("sb3")
    actor, actor_target, critic, critic_target = model.actor, model.actor_target, model.critic, model.critic_target
    stored = {k: torch.from_numpy(v) for k, v in data.items()}
    generator = torch.Generator().manual_seed(0)
    actor_params, critic_params = list(actor.parameters()), list(critic.parameters())
    targets = list(actor_target.parameters()) + list(critic_target.parameters())
    sources = actor_params + critic_params

    def critic_step(obs, action, reward, next_obs, done, noise):
        with torch.no_grad():
            next_action = (actor_target(next_obs) + noise.clamp(-NOISE_CLIP, NOISE_CLIP)).clamp(-1, 1)
            next_q = torch.min(*critic_target(next_obs, next_action))
            target = reward[:, None] + (1 - done[:, None]) * GAMMA * next_q
        loss = sum(F.mse_loss(q, target) for q in critic(obs, action))
        critic.optimizer.zero_grad()
        loss.backward()
        critic.optimizer.step()

    def actor_step(obs):
        loss = -critic.q1_forward(obs, actor(obs)).mean()
        actor.optimizer.zero_grad()
        loss.backward()
        actor.optimizer.step()
        with torch.no_grad():
            torch._foreach_mul_(targets, 1 - TAU)
            torch._foreach_add_(targets, sources, alpha=TAU)

    if compiled:
        critic_step = torch.compile(critic_step)
        actor_step = torch.compile(actor_step)

    def step_round() -> None:
        for k in range(steps):
            rows = torch.randint(0, STORED, (BATCH,), generator=generator)
            noise = torch.randn((BATCH, ACTION), generator=generator) * TARGET_NOISE
            critic_step(stored["obs"][rows], stored["action"][rows], stored["reward"][rows],
                        stored["next_obs"][rows], stored["done"][rows], noise)
            if k % DELAY == 0:
                actor_step(stored["obs"][rows])
    return timed(step_round, steps, rounds)


def bench_sbx(data: dict[str, np.ndarray], steps: int, rounds: int) -> float | None:
    try:
        import sbx
    except ImportError:
        return None
    model = sbx.TD3("MlpPolicy", env(), learning_rate=LR, buffer_size=STORED + 10, learning_starts=0,
                    batch_size=BATCH, tau=TAU, gamma=GAMMA, policy_delay=DELAY, target_policy_noise=TARGET_NOISE,
                    target_noise_clip=NOISE_CLIP, policy_kwargs={"net_arch": NET}, seed=0, verbose=0)
    fill(model.replay_buffer, data)
    model._logger = __import__("stable_baselines3.common.logger", fromlist=["configure"]).configure(None, [])
    return timed(lambda: model.train(steps, BATCH), steps, rounds)


LEARNERS = {
    "pipeline": "pipeline (barn-train today: SB3 TD3, n-step 4 buffer)",
    "sb3": "sb3 (TD3, one-step buffer)",
    "torch": "torch, the same update, eager",
    "compiled": "torch, the same update, torch.compile",
    "sbx": "sbx (JAX, jit)",
}


def measure(name: str, steps: int, rounds: int) -> float | None:
    """One learner's ms per gradient step, in this process (None: sbx is not installed)."""
    data = transitions()
    if name in ("pipeline", "sb3"):
        return bench_sb3(name, data, steps, rounds)
    if name in ("torch", "compiled"):
        return torch_update(name == "compiled", data, steps, rounds)
    return bench_sbx(data, steps, rounds)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=500, help="gradient steps a round")
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--passes", type=int, default=2, help="times each learner is timed, in turn")
    parser.add_argument("--threads", type=int, default=1, help="torch's and XLA's CPU threads (barn-train's 1)")
    parser.add_argument("--only", choices=list(LEARNERS), help=argparse.SUPPRESS)  # one learner, this process
    parser.add_argument("--out", help="also write the table here")
    args = parser.parse_args()
    if args.steps < DELAY or min(args.rounds, args.threads, args.passes) < 1:
        raise SystemExit(f"learner_bench: --steps must be >= {DELAY}, --rounds, --passes and --threads >= 1")
    import os

    if args.threads == 1:  # before JAX starts: XLA's CPU backend then runs one thread
        os.environ["XLA_FLAGS"] = (os.environ.get("XLA_FLAGS", "") + " --xla_cpu_multi_thread_eigen=false "
                                   "intra_op_parallelism_threads=1").strip()
    import torch

    torch.set_num_threads(args.threads)
    if args.only:
        print(json.dumps({"ms": measure(args.only, args.steps, args.rounds)}))
        return 0
    # Each learner in a process of its own (a compiled or JAX run leaves threads and state
    # behind that slow whatever runs after it in the same process), in turn, `passes` times.
    timings: dict[str, list[float]] = {name: [] for name in LEARNERS}
    for _ in range(args.passes):
        for name in LEARNERS:
            command = [sys.executable, __file__, "--only", name, "--steps", str(args.steps), "--rounds",
                       str(args.rounds), "--threads", str(args.threads)]
            result = subprocess.run(command, capture_output=True, text=True)
            if result.returncode != 0:
                raise SystemExit(f"learner_bench: {name} failed: {result.stderr.strip()[-2000:]}")
            ms = json.loads(result.stdout.strip().splitlines()[-1])["ms"]
            if ms is not None:
                timings[name].append(ms)
    sbx_version = ""
    try:
        import sbx

        sbx_version = f" {sbx.__version__}"
    except ImportError:
        pass
    base = statistics.median(timings["pipeline"])
    lines = [f"TD3 gradient step, state {STATE}, action {ACTION}, net {NET}, batch {BATCH}, policy delay {DELAY}; "
             f"each learner in its own process, {args.passes} passes in turn, each the median of {args.rounds} "
             f"rounds of {args.steps} steps; torch {torch.__version__}, {args.threads} thread(s)", "",
             "| learner | ms per gradient step (median of passes) | passes | against barn-train's |",
             "|---|---|---|---|"]
    for name, label in LEARNERS.items():
        if not timings[name]:
            lines.append(f"| {label} | (not installed: `pip install sbx-rl`) | | |")
            continue
        ms = statistics.median(timings[name])
        label = label.replace("sbx", "sbx" + sbx_version, 1) if name == "sbx" else label
        lines.append(f"| {label} | {ms:.2f} | {', '.join(f'{t:.2f}' for t in timings[name])} | {base / ms:.2f}x |")
    emit(lines, args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
