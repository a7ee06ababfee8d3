"""The five stages of the seed paper's method, each reading its inputs from earlier stages'
folders and writing its artefacts under DIR/<stage>/, `stage.json` last (a stage is done
when its stage.json exists).

  vae  scans from the default stack driving over the configured world sets -> the VAE;
       encoder.msgpack: the scan input with the encoder (mean path), POLICY.md form
  pt   TD3 on barn_gym/Tuning-v0 (controller fc10), state = the scan latent -> policy.msgpack
  rc   TD3 on barn_gym/Compensation-v0 under the frozen pt policy -> policy.msgpack
  pt2  TD3 on the tuning face with controller rc50 (the frozen rc policy), from pt's weights
  eval Table I through barn-eval with the frozen policies
"""

from __future__ import annotations

import copy
import json
import pathlib
import time
from typing import Any

import gymnasium as gym
import msgpack
import numpy as np
import torch

from barn_gym.pipeline import features as feat
from barn_gym.pipeline.envs import (
    COMPENSATION_ID,
    COMPENSATION_POLICY_KEYS,
    TUNING_ID,
    TUNING_POLICY_KEYS,
    env_kwargs,
    face_config,
    make_env,
)
from barn_gym.pipeline.export import input_entry, policy_bytes
from barn_gym.pipeline.policy_check import check_outputs, check_policy, engine_outputs, max_difference
from barn_gym.pipeline.progress import TensorBoard, bar, log_line

DONE = "stage.json"


class StageInputMissing(RuntimeError):
    """A stage needs an earlier stage's artefacts that are not there."""


def stage_done(folder: pathlib.Path) -> bool:
    return (folder / DONE).is_file()


def finish(folder: pathlib.Path, record: dict[str, Any]) -> dict[str, Any]:
    (folder / DONE).write_text(json.dumps(record, indent=2) + "\n")
    return record


def need(root: pathlib.Path, stage: str, file: str) -> pathlib.Path:
    path = root / stage / file
    if not stage_done(root / stage) or not path.is_file():
        raise StageInputMissing(f"this stage needs the {stage} stage's {file}; run the {stage} stage first "
                                f"(--stages {stage},...)")
    return path


def load_encoder(root: pathlib.Path) -> tuple[torch.nn.Sequential, float]:
    from barn_gym.pipeline.vae import ScanVAE

    saved: dict[str, Any] = torch.load(need(root, "vae", "vae.pt"), weights_only=True)
    model = ScanVAE(int(saved["latent"]), [int(h) for h in saved["hidden"]])
    model.load_state_dict(saved["state_dict"])
    return model.mean_encoder().eval(), float(saved["laser_clip"])


# --------------------------------------------------------------------------- vae


def collect_scans(config: dict[str, Any], seed: int) -> np.ndarray:
    """Laser scans (N x 720, metres) seen while the default stack drives: an equal share
    from each configured world set, one scan per 1 Hz tuning step with the default
    parameters, all envs of a set stepped together."""
    from barn_gym.train import baseline_action

    run, vae = config["run"], config["vae"]
    sets = vae["world_sets"]
    shares = [vae["scans"] // len(sets) + (1 if i < vae["scans"] % len(sets) else 0) for i in range(len(sets))]
    scans: list[np.ndarray] = []
    progress = bar(vae["scans"], "vae: collecting scans", "scan")
    for world_set, share in zip(sets, shares, strict=True):
        if share == 0:
            continue  # fewer scans than world sets: the last sets give none
        kwargs = env_kwargs(run, world_set)
        venv = gym.make_vec(TUNING_ID, num_envs=min(vae["envs"], share), **kwargs)
        try:
            act = baseline_action(venv)
            obs, _ = venv.reset(seed=seed)
            got = 0
            while got < share:
                take = min(share - got, venv.num_envs)
                scans.append(np.asarray(obs[feat.obs_name(feat.SCAN)][:take], np.float32))
                got += take
                progress.update(take)
                obs, *_ = venv.step(act(obs))
        finally:
            venv.close()
    progress.close()
    return np.concatenate(scans)


def run_vae(root: pathlib.Path, config: dict[str, Any], seed: int) -> dict[str, Any]:
    from barn_gym.pipeline.vae import reconstruction_rmse, train_vae

    folder = root / "vae"
    folder.mkdir(parents=True, exist_ok=True)
    vae = config["vae"]
    laser_clip = 2.0  # the faces' laser_clip default (m); the VAE and the policies share it
    start = time.perf_counter()
    scans = collect_scans(config, seed)
    collect_seconds = time.perf_counter() - start
    rng = np.random.default_rng(seed)
    order = rng.permutation(len(scans))
    held = max(1, int(round(vae["held_out"] * len(scans))))
    if len(scans) - held < 1:
        raise ValueError(f"vae.scans = {vae['scans']} leaves nothing to train on after the held-out share")
    unit = np.clip(scans / laser_clip, 0.0, 1.0).astype(np.float32)
    train, held_out = unit[order[held:]], unit[order[:held]]
    board = TensorBoard(folder / "tb")
    progress = bar(vae["epochs"], "vae: training", "epoch")

    def on_epoch(epoch: int, loss: float, rmse: float) -> None:
        board.scalar("vae/loss", loss, epoch)
        board.scalar("vae/held_out_rmse_m", rmse, epoch)
        progress.update(1)
        progress.set_postfix(rmse=f"{rmse:.3f} m")

    t = time.perf_counter()
    model, history = train_vae(train, held_out, vae["latent"], vae["hidden"], vae["epochs"], vae["batch_size"],
                               vae["learning_rate"], vae["beta"], seed, laser_clip, on_epoch)
    train_seconds = time.perf_counter() - t
    progress.close()
    board.close()
    torch.save({"state_dict": model.state_dict(), "latent": vae["latent"], "hidden": vae["hidden"],
                "laser_clip": laser_clip}, folder / "vae.pt")
    encoder = model.mean_encoder().eval()
    scan_spec = feat.scan_input(laser_clip)
    entry = input_entry(scan_spec, encoder)
    (folder / "encoder.msgpack").write_bytes(msgpack.packb(entry, use_bin_type=True))
    # The encoder alone through the engine: a policy of the scan input and an identity
    # layer outputs the latent itself.
    linear = torch.nn.Linear(vae["latent"], vae["latent"])
    with torch.no_grad():
        linear.weight.copy_(torch.eye(vae["latent"]))
        linear.bias.zero_()
    identity = torch.nn.Sequential(linear)
    probe = policy_bytes("tuning", {"laser_clip": laser_clip}, [scan_spec], encoder, identity)
    check_scans = {feat.obs_name(feat.SCAN): scans[order[:256]]}
    features = feat.FeatureEncoder([scan_spec], encoder).exact()
    difference = check_policy(probe, check_scans, features, "vae encoder")
    (folder / "history.json").write_text(json.dumps(history, indent=2) + "\n")
    rmse = reconstruction_rmse(model, held_out, laser_clip)
    baseline = float(np.sqrt(((held_out - train.mean(axis=0)) ** 2).mean()) * laser_clip)
    log_line(f"vae: {len(scans)} scans ({collect_seconds:.0f} s), held-out reconstruction RMSE {rmse:.4f} m "
             f"(the mean scan: {baseline:.4f} m), encoder check max |PyTorch - C++| {difference:.2e}")
    return finish(folder, {
        "stage": "vae", "seconds": time.perf_counter() - start, "collect_seconds": collect_seconds,
        "train_seconds": train_seconds, "scans": int(len(scans)), "train_scans": int(len(train)),
        "held_out_scans": int(len(held_out)), "held_out_rmse_m": rmse, "mean_scan_rmse_m": baseline,
        "latent": vae["latent"], "encoder_check_max_abs_difference": difference})


# --------------------------------------------------------------------------- TD3 stages


def _td3_stage(root: pathlib.Path, config: dict[str, Any], stage: str, seed: int) -> dict[str, Any]:
    from barn_gym.pipeline.td3_stage import train_td3

    folder = root / stage
    folder.mkdir(parents=True, exist_ok=True)
    run, settings = config["run"], config[stage]
    encoder, laser_clip = load_encoder(root)
    policies: dict[str, bytes] = {}
    init_from = None
    if stage == "pt":
        env_id, extra = TUNING_ID, {"controller": "fc10"}
    elif stage == "rc":
        env_id, extra = COMPENSATION_ID, {}
        policies["tuning"] = need(root, "pt", "policy.msgpack").read_bytes()
    else:
        env_id, extra = TUNING_ID, {"controller": "rc50"}
        policies["compensation"] = need(root, "rc", "policy.msgpack").read_bytes()
        init_from = need(root, "pt", "model.zip")
    if env_id == TUNING_ID and settings["observe"]:
        extra["observe"] = settings["observe"]  # (an empty list would carry no element type)
    start = time.perf_counter()
    raw_env = make_env(env_id, settings["envs"], run, policies, **extra)
    try:
        if env_id == TUNING_ID:
            fc = face_config(raw_env, TUNING_POLICY_KEYS)
            inputs = feat.tuning_inputs(laser_clip, settings["observe"], len(fc["tuned_params"]))
            face = "tuning"
        else:
            fc = face_config(raw_env, COMPENSATION_POLICY_KEYS)
            inputs = feat.compensation_inputs(laser_clip)
            face = "compensation"
        if abs(float(fc["laser_clip"]) - laser_clip) > 1e-9:
            raise ValueError(f"the face clips the laser at {fc['laser_clip']} m, the VAE was trained at {laser_clip} m")
        features = feat.FeatureEncoder(inputs, encoder)
        # The controller's 0.1 s windows are the paper's fixed-length episodes (see
        # FeatureVecEnv); the tuning face's 100 s limit is a real truncation.
        venv = feat.FeatureVecEnv(raw_env, features, fixed_length_episodes=env_id == COMPENSATION_ID)
        actor: torch.nn.Sequential
        if settings["algo"] == "torchrl":
            from barn_gym.pipeline.torchrl_td3 import train_torchrl_td3

            actor, report, check_inputs = train_torchrl_td3(stage, venv, settings, seed, folder)
        else:
            model, report, check_inputs = train_td3(stage, venv, settings, seed, folder, init_from)
            actor = model.actor.mu
    finally:
        raw_env.close()
    actor = actor.cpu().eval()
    data = policy_bytes(face, fc, inputs, encoder, actor)

    exact_features, exact_actor = features.exact(), copy.deepcopy(actor).double()

    @torch.no_grad()
    def exact_forward(obs: dict[str, Any]) -> np.ndarray:
        return exact_actor(torch.from_numpy(exact_features(obs))).numpy()

    @torch.no_grad()
    def float32_forward(obs: dict[str, Any]) -> np.ndarray:
        return actor(torch.from_numpy(features(obs))).numpy()

    got = engine_outputs(data, check_inputs)
    difference = check_outputs(got, exact_forward(check_inputs), f"{stage} policy")
    float32_difference = max_difference(got, float32_forward(check_inputs))
    (folder / "policy.msgpack").write_bytes(data)
    np.savez_compressed(folder / "check_inputs.npz", **check_inputs)  # type: ignore[arg-type]
    from barn_gym.pipeline.plots import learning_curve

    learning_curve(folder / "curve.csv", folder / "curve.png", stage)
    seconds = time.perf_counter() - start
    log_line(f"{stage}: {report['env_steps']} env steps, {report['gradient_steps']} gradient steps in "
             f"{report['seconds']:.0f} s ({report['env_steps_per_second']:.0f} env steps/s, "
             f"{report['gradient_steps_per_second']:.0f} gradient steps/s), {report['episodes']} episodes; "
             f"policy check max |PyTorch (float64) - C++| {difference:.2e} on "
             f"{len(next(iter(check_inputs.values())))} inputs (PyTorch float32: {float32_difference:.2e})")
    return finish(folder, {"stage": stage, "seconds": seconds, "algo": settings["algo"], **report,
                           "policy_check_max_abs_difference": difference,
                           "float32_pytorch_vs_engine_max_abs_difference": float32_difference,
                           "policy_check_inputs": int(len(next(iter(check_inputs.values()))))})


def run_pt(root: pathlib.Path, config: dict[str, Any], seed: int) -> dict[str, Any]:
    return _td3_stage(root, config, "pt", seed)


def run_rc(root: pathlib.Path, config: dict[str, Any], seed: int) -> dict[str, Any]:
    return _td3_stage(root, config, "rc", seed)


def run_pt2(root: pathlib.Path, config: dict[str, Any], seed: int) -> dict[str, Any]:
    return _td3_stage(root, config, "pt2", seed)


# --------------------------------------------------------------------------- eval


def run_eval(root: pathlib.Path, config: dict[str, Any], seed: int) -> dict[str, Any]:
    from barn_gym.pipeline.table1 import ROWS, combine, evaluate_row, markdown, write_table

    folder = root / "eval"
    folder.mkdir(parents=True, exist_ok=True)
    paths = {stage: need(root, stage, "policy.msgpack") for stage in ("pt", "rc", "pt2")}
    start = time.perf_counter()
    rows: dict[str, dict[str, float]] = {}
    progress = bar(len(ROWS), f"eval: Table I on {config['eval']['world_set']}", "row")
    for method, tuning, compensation in ROWS:
        progress.set_postfix(row=method)
        rows[method] = evaluate_row(method, paths[tuning] if tuning else None,
                                    paths[compensation] if compensation else None,
                                    folder / f"{method.replace('+', '_')}.json", config["run"], config["eval"], seed)
        progress.update(1)
    progress.close()
    (folder / "rows.json").write_text(json.dumps(rows, indent=2) + "\n")
    table = combine([rows], config["run"], config["eval"], [seed])
    write_table(table, folder)
    print(markdown(table), flush=True)
    return finish(folder, {"stage": "eval", "seconds": time.perf_counter() - start, "rows": rows})


RUNNERS = {"vae": run_vae, "pt": run_pt, "rc": run_rc, "pt2": run_pt2, "eval": run_eval}
