"""The vae stage: laser scans seen while the default stack drives over the configured world
sets, the scan VAE trained on them (a share held out for the reconstruction error), and its
encoder exported in POLICY.md form (encoder.msgpack) and checked through the engine."""

from __future__ import annotations

import json
import pathlib
import time
from typing import Any

import gymnasium as gym
import msgpack
import numpy as np
import torch

from barn_gym.actions import default_action
from barn_gym.pipeline import features as feat
from barn_gym.pipeline.config import Config
from barn_gym.pipeline.envs import TUNING_ID, env_kwargs, scan_spec_of
from barn_gym.pipeline.export import input_entry, policy_bytes
from barn_gym.pipeline.policy_check import check_policy
from barn_gym.pipeline.progress import TensorBoard, bar, log_line
from barn_gym.pipeline.stages.common import finish


def collect_scans(config: Config, seed: int) -> tuple[np.ndarray, float]:
    """Laser scans (N x the face's beams, metres) seen while the default stack drives: an
    equal share from each configured world set, one scan per 1 Hz tuning step with the
    default parameters, all envs of a set stepped together; and the faces' laser clip (m)."""
    run, vae = config.run, config.vae
    sets = vae.world_sets
    shares = [vae.scans // len(sets) + (1 if i < vae.scans % len(sets) else 0) for i in range(len(sets))]
    scans: list[np.ndarray] = []
    laser_clip: float | None = None
    progress = bar(vae.scans, "vae: collecting scans", "scan")
    for world_set, share in zip(sets, shares, strict=True):
        if share == 0:
            continue  # fewer scans than world sets: the last sets give none
        kwargs = env_kwargs(run, world_set)
        venv = gym.make_vec(TUNING_ID, num_envs=min(vae.envs, share), **kwargs)
        try:
            _, laser_clip = scan_spec_of(venv.unwrapped)
            act = default_action(venv)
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
    assert laser_clip is not None  # at least one world set gave scans
    return np.concatenate(scans), laser_clip


def run(stage: str, root: pathlib.Path, config: Config, seed: int, resume: bool = False) -> dict[str, Any]:
    from barn_gym.pipeline.vae import reconstruction_rmse, train_vae

    folder = root / "vae"
    folder.mkdir(parents=True, exist_ok=True)
    vae = config.vae
    start = time.perf_counter()
    # The faces' laser_clip: the VAE and the policies share it.
    scans, laser_clip = collect_scans(config, seed)
    collect_seconds = time.perf_counter() - start
    rng = np.random.default_rng(seed)
    order = rng.permutation(len(scans))
    held = max(1, int(round(vae.held_out * len(scans))))
    if len(scans) - held < 1:
        raise ValueError(f"vae.scans = {vae.scans} leaves nothing to train on after the held-out share")
    unit = np.clip(scans / laser_clip, 0.0, 1.0).astype(np.float32)
    train, held_out = unit[order[held:]], unit[order[:held]]
    board = TensorBoard(folder / "tb")
    progress = bar(vae.epochs, "vae: training", "epoch")

    def on_epoch(epoch: int, loss: float, rmse: float) -> None:
        board.scalar("vae/loss", loss, epoch)
        board.scalar("vae/held_out_rmse_m", rmse, epoch)
        progress.update(1)
        progress.set_postfix(rmse=f"{rmse:.3f} m")

    t = time.perf_counter()
    model, history = train_vae(train, held_out, vae.latent, vae.hidden, vae.epochs, vae.batch_size,
                               vae.learning_rate, vae.beta, seed, laser_clip, on_epoch)
    train_seconds = time.perf_counter() - t
    progress.close()
    board.close()
    torch.save({"state_dict": model.state_dict(), "latent": vae.latent, "hidden": vae.hidden,
                "laser_clip": laser_clip, "beams": int(scans.shape[1])}, folder / "vae.pt")
    encoder = model.mean_encoder().eval()
    scan_spec = feat.scan_input(laser_clip, scans.shape[1])
    entry = input_entry(scan_spec, encoder)
    (folder / "encoder.msgpack").write_bytes(msgpack.packb(entry, use_bin_type=True))
    # The encoder alone through the engine: a policy of the scan input and an identity
    # layer outputs the latent itself.
    linear = torch.nn.Linear(vae.latent, vae.latent)
    with torch.no_grad():
        linear.weight.copy_(torch.eye(vae.latent))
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
        "latent": vae.latent, "encoder_check_max_abs_difference": difference})
