"""A short TD3 run on one face, then an evaluation against the untuned baseline: a minimal
example of training against barn-gym and a template for longer runs (the seed paper's whole
method is barn-train; `make demo` runs that).

    python -m barn_gym.train --face tuning --steps 1500 --out out/train

Training: stable-baselines3 TD3 with a MultiInputPolicy on `--envs` server-side envs of
`--world-set` (the embedded default worlds unless told otherwise). Evaluation: one
episode per world of `--eval-worlds` (indices into the eval world set), same seeds for
the trained policy and the baseline, which is the face's do-nothing action: for the
tuning face the default TEB parameters, for the compensation face zero feedback (fc50).
Writes the SB3 model (model.zip) and a JSON report; prints a table.
"""

from __future__ import annotations

import argparse
import json
import pathlib
import time
from collections.abc import Callable, Sequence
from typing import Any

import gymnasium as gym
import numpy as np

import barn_gym  # noqa: F401  (registers the ids)
from barn_gym._types import Array
from barn_gym.actions import default_action
from barn_gym.errors import BarnGymError
from barn_gym.faces import BUILT_IN_FACES

ENV_IDS = {face: env_id for env_id, face in BUILT_IN_FACES.items()}

# A policy for an eval vector env: observations of all envs to their actions.
Policy = Callable[[dict[str, Array]], Array]


def baseline_action(venv: Any) -> Policy:
    """The action that leaves the stack as it is: default parameters / no feedback."""
    return default_action(venv)


def evaluate(env_id: str, policy_for: Callable[[Any], Policy], world_indices: Sequence[int], seed: int,
             env_kwargs: dict[str, Any], address: str | None = None) -> list[dict[str, Any]]:
    """One episode per world (all at once, one env each); per-world end-of-episode infos."""
    venv = gym.make_vec(env_id, num_envs=len(world_indices), address=address, **env_kwargs)
    try:
        act = policy_for(venv)
        obs, _ = venv.reset(seed=seed, options={"world_index": list(world_indices)})
        results: list[dict[str, Any] | None] = [None] * venv.num_envs
        returns = np.zeros(venv.num_envs)
        while any(r is None for r in results):
            obs, reward, terminated, truncated, info = venv.step(act(obs))
            returns += np.where([r is None for r in results], reward, 0.0)
            for ended in np.flatnonzero(terminated | truncated):
                j = int(ended)
                if results[j] is None:
                    final = info["final_info"]
                    row = {k: (v[j].item() if isinstance(v[j], np.generic) else v[j])
                           for k, v in final.items() if not k.startswith("_") and np.ndim(v[j]) == 0}
                    row["return"] = float(returns[j])
                    results[j] = row
        return [r for r in results if r is not None]
    finally:
        venv.close()


def summarise(results: list[dict[str, Any]]) -> dict[str, float]:
    keys = [k for k in ("success", "collision", "timeout", "time", "score", "tracking_error", "return")
            if k in results[0]]
    return {k: float(np.mean([r[k] for r in results])) for k in keys}


def main(argv: Sequence[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python -m barn_gym.train", description=__doc__.split("\n\n")[0])
    parser.add_argument("--face", choices=sorted(ENV_IDS), default="tuning",
                        help="the env face to train on (default: tuning)")
    parser.add_argument("--planner", choices=("teb", "dwa"), default="teb",
                        help="local planner: TEB (the seed paper's) or DWA (BARN's baseline)")
    parser.add_argument("--steps", type=int, default=1500, help="TD3 env steps (all envs together)")
    parser.add_argument("--learning-starts", type=int, default=300, help="random steps before learning")
    parser.add_argument("--envs", type=int, default=4, help="server-side envs to train on")
    parser.add_argument("--world-set", default="default", help="training worlds (see barn-worlds)")
    parser.add_argument("--eval-world-set", default="default", help="evaluation worlds (default: the embedded ones)")
    parser.add_argument("--eval-worlds", default="0:10", help="START:COUNT indices into the eval set")
    parser.add_argument("--seed", type=int, default=0, help="seed of the training and the evaluation episodes")
    parser.add_argument("--address", help="a running barn-server, or several comma-separated (default: "
                        "BARN_SERVERS if set, else start one)")
    parser.add_argument("--timeout", type=float, default=60.0,
                        help="seconds a request may wait for its server before that server counts as gone "
                             "(default: 60)")
    parser.add_argument("--out", default="out/train", help="folder for model.zip and report.json")
    args = parser.parse_args(argv)
    try:
        start, count = (int(x) for x in args.eval_worlds.split(":"))
    except ValueError:
        parser.error(f"--eval-worlds must be START:COUNT, got {args.eval_worlds!r}")
    if args.steps < 1 or args.envs < 1 or count < 1 or start < 0:
        parser.error("--steps, --envs and the eval world count must be positive")
    if not args.timeout > 0:
        parser.error(f"--timeout must be a positive number of seconds, got {args.timeout}")
    from stable_baselines3 import TD3
    from stable_baselines3.common.logger import Logger
    from stable_baselines3.common.noise import NormalActionNoise

    from barn_gym.sb3 import LostEpisodes, make_sb3_vec_env

    env_id = ENV_IDS[args.face]
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    try:
        venv = make_sb3_vec_env(env_id, n_envs=args.envs, address=args.address, world_set=args.world_set,
                                planner=args.planner, timeout=args.timeout)
        width = int(np.prod(venv.action_space.shape or (0,)))
        model = TD3("MultiInputPolicy", venv, learning_starts=args.learning_starts, batch_size=256,
                    train_freq=1, gradient_steps=1, seed=args.seed, verbose=0,
                    action_noise=NormalActionNoise(np.zeros(width), 0.1 * np.ones(width)))
        model.set_logger(Logger(folder=None, output_formats=[]))  # else learn() leaves an empty temp folder
        print(f"train: TD3 on {env_id} ({args.planner}), {args.envs} envs of {args.world_set}, "
              f"{args.steps} steps", flush=True)
        t = time.perf_counter()
        lost = LostEpisodes()
        model.learn(total_timesteps=args.steps, callback=lost)
        train_seconds = time.perf_counter() - t
        servers = venv.venv.server_usage()
        venv.close()
        model.save(out / "model.zip")

        def trained(v: Any) -> Policy:
            return lambda obs: model.predict(obs, deterministic=True)[0]

        worlds = range(start, start + count)
        kwargs = {"world_set": args.eval_world_set, "planner": args.planner, "timeout": args.timeout}
        print(f"evaluate: {count} worlds of {args.eval_world_set}, trained policy and baseline", flush=True)
        policy_results = evaluate(env_id, trained, worlds, args.seed + 1, kwargs, args.address)
        baseline_results = evaluate(env_id, baseline_action, worlds, args.seed + 1, kwargs, args.address)
    except BarnGymError as error:
        raise SystemExit(f"train: {error}") from error
    report: dict[str, Any] = {
        "env_id": env_id,
        "planner": args.planner,
        "train": {"steps": args.steps, "envs": args.envs, "world_set": args.world_set,
                  "seconds": train_seconds, "steps_per_second": args.steps / train_seconds,
                  "lost_episodes": lost.count, "lost_reasons": dict(lost.reasons), "servers": servers},
        "eval": {"world_set": args.eval_world_set, "worlds": list(worlds),
                 "trained": summarise(policy_results), "baseline": summarise(baseline_results),
                 "per_world": {"trained": policy_results, "baseline": baseline_results}}}
    (out / "report.json").write_text(json.dumps(report, indent=2) + "\n")
    print(f"train: {args.steps} steps in {train_seconds:.0f} s ({args.steps / train_seconds:.0f} steps/s)")
    if len(servers) > 1 or lost.count:
        # A farm: what each server did, and the episodes lost to a server that failed.
        for s in servers:
            print(f"train: server {s['address']}: {s['envs']} envs, {s['env_steps']} env steps, "
                  f"group made {s['made']} time(s), {s['lost_steps']} env steps lost"
                  + (", down at the end" if s["down"] else ""))
        print(f"train: {lost.count} episodes lost" + "".join(
            f"\ntrain:   {n} x {why}" for why, n in lost.reasons.most_common(3)))
    keys = list(report["eval"]["trained"])
    print(f"{'policy':<9}" + "".join(f"{k:>15}" for k in keys))
    for name in ("trained", "baseline"):
        print(f"{name:<9}" + "".join(f"{report['eval'][name][k]:>15.3f}" for k in keys))
    print(f"train: model {out / 'model.zip'}, report {out / 'report.json'}")


if __name__ == "__main__":
    main()
