"""The stages of the seed paper's method, each reading its inputs from earlier stages'
folders and writing its artefacts under DIR/<stage>/, `stage.json` last (a stage is done
when its stage.json exists).

  vae   scans from the default stack driving over the configured world sets -> the VAE;
        encoder.msgpack: the scan input with the encoder (mean path), POLICY.md form
  fixed the best constant setting of the tuned parameters on training worlds (CMA-ES through
        barn-eval): the floor a learned tuner must beat -> setting.json
  pt    TD3 on barn_gym/Tuning-v0 (controller fc10), state = the scan latent -> policy.msgpack
  rc    TD3 on barn_gym/Compensation-v0 under the frozen pt policy -> policy.msgpack
  pt2   TD3 on the tuning face with controller rc50 (the frozen rc policy), from pt's weights
  eval  Table I through barn-eval with the frozen policies (and the fixed setting)

A TD3 stage validates the whole stack on held-out training worlds as it trains (when its
validate_every is set) and exports the best validated policy (select = best); it
checkpoints every run.checkpoint_minutes, and a killed stage goes on from there (--resume).
"""

from __future__ import annotations

import copy
import json
import pathlib
import shutil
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


def run_vae(root: pathlib.Path, config: dict[str, Any], seed: int, resume: bool = False) -> dict[str, Any]:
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


TUNING_STAGE_FACE_KEYS = ("observe", "stuck_seconds", "timeout_terminates")
COMPENSATION_STAGE_FACE_KEYS = ("w_effort", "reward_pose")
SELECTED_MODEL = "policy_model.zip"  # the SB3 model whose actor policy.msgpack holds


def _td3_stage(root: pathlib.Path, config: dict[str, Any], stage: str, seed: int,
               resume: bool = False) -> dict[str, Any]:
    from barn_gym.pipeline.td3_stage import train_td3
    from barn_gym.pipeline.validation import Validator

    folder = root / stage
    folder.mkdir(parents=True, exist_ok=True)
    run, settings = config["run"], config[stage]
    encoder, laser_clip = load_encoder(root)
    frozen_paths: dict[str, pathlib.Path] = {}
    init_from = None
    if stage == "pt":
        env_id, extra = TUNING_ID, {"controller": "fc10"}
    elif stage == "rc":
        env_id, extra = COMPENSATION_ID, {}
        frozen_paths["tuning"] = need(root, "pt", "policy.msgpack")
    else:
        env_id, extra = TUNING_ID, {"controller": "rc50"}
        frozen_paths["compensation"] = need(root, "rc", "policy.msgpack")
        init_from = need(root, "pt", SELECTED_MODEL)
    policies = {role: path.read_bytes() for role, path in frozen_paths.items()}
    face_keys = TUNING_STAGE_FACE_KEYS if env_id == TUNING_ID else COMPENSATION_STAGE_FACE_KEYS
    for key in face_keys:
        if key == "observe" and not settings[key]:
            continue  # (an empty list would carry no element type)
        extra[key] = settings[key]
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
        # FeatureVecEnv); the tuning face's ends are the judge's (and the stuck ending).
        venv = feat.FeatureVecEnv(raw_env, features, fixed_length_episodes=env_id == COMPENSATION_ID)

        def export(actor: torch.nn.Sequential) -> bytes:
            return policy_bytes(face, fc, inputs, encoder, copy.deepcopy(actor).cpu().eval())

        validator = None
        if settings["validate_every"] > 0:
            validator = Validator(stage, face, run, config["validate"], seed, frozen_paths, folder)
        best: bytes | None = None
        actor: torch.nn.Sequential
        if settings["algo"] == "torchrl":
            from barn_gym.pipeline.torchrl_td3 import train_torchrl_td3

            actor, report, check_inputs = train_torchrl_td3(stage, venv, settings, seed, folder)
        else:
            init_action = None
            if stage == "pt" and settings["init"] == "fixed":
                init_action = json.loads(need(root, "fixed", "setting.json").read_text())["action"]
            elif stage == "rc" and settings["init"] == "zero":
                shape = venv.action_space.shape
                assert shape is not None  # the compensation face's action is a Box
                init_action = [0.0] * int(np.prod(shape))
            model, report, check_inputs, best = train_td3(stage, venv, settings, run, seed, folder, init_from,
                                                          validator, export, resume, init_action)
            if best is not None:
                # The stage exports its best validated checkpoint: its weights are checked below.
                model.set_parameters(str(folder / "best_model.zip"), exact_match=True, device="cpu")
                shutil.copyfile(folder / "best_model.zip", folder / SELECTED_MODEL)
            else:
                shutil.copyfile(folder / "model.zip", folder / SELECTED_MODEL)
            actor = model.actor.mu
    finally:
        raw_env.close()
    actor = actor.cpu().eval()
    data = policy_bytes(face, fc, inputs, encoder, actor)
    if best is not None and data != best:
        raise RuntimeError(f"{stage}: the best checkpoint's weights do not export to the validated policy")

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
    from barn_gym.pipeline.plots import learning_curve, validation_curve

    learning_curve(folder / "curve.csv", folder / "curve.png", stage)
    if (folder / "validation.csv").is_file():
        validation_curve(folder / "validation.csv", folder / "validation.png", stage,
                         config["validate"]["world_set"])
    seconds = time.perf_counter() - start
    selected = report.get("selected")
    chosen = (f"; exported the best validated checkpoint (at {int(selected['env_steps'])} env steps: success "
              f"{selected['success']:.3f}, score {selected['score']:.3f} on {config['validate']['world_set']})"
              if selected else "")
    log_line(f"{stage}: {report['env_steps']} env steps, {report['gradient_steps']} gradient steps in "
             f"{report['seconds']:.0f} s ({report['env_steps_per_second']:.0f} env steps/s, "
             f"{report['gradient_steps_per_second']:.0f} gradient steps/s), {report['episodes']} episodes; "
             f"policy check max |PyTorch (float64) - C++| {difference:.2e} on "
             f"{len(next(iter(check_inputs.values())))} inputs (PyTorch float32: {float32_difference:.2e})"
             + chosen)
    return finish(folder, {"stage": stage, "seconds": seconds, "algo": settings["algo"], **report,
                           "policy_check_max_abs_difference": difference,
                           "float32_pytorch_vs_engine_max_abs_difference": float32_difference,
                           "policy_check_inputs": int(len(next(iter(check_inputs.values()))))})


def run_pt(root: pathlib.Path, config: dict[str, Any], seed: int, resume: bool = False) -> dict[str, Any]:
    return _td3_stage(root, config, "pt", seed, resume)


def run_rc(root: pathlib.Path, config: dict[str, Any], seed: int, resume: bool = False) -> dict[str, Any]:
    return _td3_stage(root, config, "rc", seed, resume)


def run_pt2(root: pathlib.Path, config: dict[str, Any], seed: int, resume: bool = False) -> dict[str, Any]:
    return _td3_stage(root, config, "pt2", seed, resume)


# --------------------------------------------------------------------------- fixed


def tuned_ranges(run: dict[str, Any]) -> tuple[list[str], list[float], list[float], list[float]]:
    """The tuning face's tuned parameters, their ranges and the untuned stack's values (from
    the server's spec and a reset of the face), so that the search covers the box the
    tuner's actions cover."""
    venv = make_env(TUNING_ID, 1, run, None, world_set="default")
    try:
        fc = face_config(venv, TUNING_POLICY_KEYS)
        venv.reset()
        defaults = [float(v) for v in venv.reset_infos[0]["params"]]
    finally:
        venv.close()
    return list(fc["tuned_params"]), list(fc["param_low"]), list(fc["param_high"]), defaults


def run_fixed(root: pathlib.Path, config: dict[str, Any], seed: int, resume: bool = False) -> dict[str, Any]:
    from barn_gym.pipeline.barn_eval import run_barn_eval
    from barn_gym.pipeline.fixed import action_for, cma_es, parameters_for, write_search
    from barn_gym.pipeline.validation import better

    folder = root / "fixed"
    folder.mkdir(parents=True, exist_ok=True)
    run, settings, validate = config["run"], config["fixed"], config["validate"]
    start = time.perf_counter()
    names, low, high, defaults = tuned_ranges(run)
    total = settings["population"] * settings["generations"]
    progress = bar(total + settings["finalists"], f"fixed: CMA-ES on {settings['world_set']}", "setting")
    best_score = -1.0

    def evaluate(x: np.ndarray, generation: int) -> tuple[float, dict[str, float]]:
        nonlocal best_score
        params = list(zip(names, parameters_for(x, low, high), strict=True))
        summary = run_barn_eval(folder / "candidate.json", run, settings["world_set"], settings["runs"],
                                settings["jobs"], seed, params=params, what="fixed-stage candidate")
        best_score = max(best_score, summary["score"])
        progress.update(1)
        progress.set_postfix(best=f"{best_score:.3f}")
        return summary["score"], {k: summary[k] for k in ("success", "collision", "timeout", "time")}

    start_action = action_for(defaults, low, high)
    candidates = cma_es(evaluate, start_action, settings["sigma"], settings["population"],
                        settings["generations"], seed)
    write_search(candidates, names, low, high, folder / "search.csv")
    # The finalists on the validation worlds (fewer chances to pick a lucky candidate).
    ranked = sorted(candidates, key=lambda c: -c.fitness)[:settings["finalists"]]
    finalists = []
    chosen: dict[str, Any] | None = None
    for c in ranked:
        params = list(zip(names, parameters_for(c.x, low, high), strict=True))
        summary = run_barn_eval(folder / "finalist.json", run, validate["world_set"], validate["runs"],
                                validate["jobs"], seed, params=params, what="fixed-stage finalist")
        progress.update(1)
        row: dict[str, Any] = {"params": dict(params), "action": [float(a) for a in c.x],
                               "search_score": c.fitness,
                               **{k: summary[k] for k in ("success", "collision", "timeout", "time", "score")}}
        finalists.append(row)
        if better(row, chosen):
            chosen = row
    progress.close()
    for scratch in ("candidate.json", "finalist.json"):
        (folder / scratch).unlink(missing_ok=True)
    assert chosen is not None
    setting = {"params": chosen["params"], "action": chosen["action"], "search_world_set": settings["world_set"],
               "validation_world_set": validate["world_set"], "validation": {k: chosen[k] for k in
                                                                            ("success", "time", "score")},
               "defaults": dict(zip(names, defaults, strict=True)), "finalists": finalists,
               "evaluations": len(candidates)}
    (folder / "setting.json").write_text(json.dumps(setting, indent=2) + "\n")
    described = ", ".join(f"{k} {v:.3g}" for k, v in chosen["params"].items())
    log_line(f"fixed: {len(candidates)} settings on {settings['world_set']} x {settings['runs']}; the best "
             f"(on {validate['world_set']}: success {chosen['success']:.3f}, time {chosen['time']:.1f} s, "
             f"score {chosen['score']:.3f}): {described}")
    return finish(folder, {"stage": "fixed", "seconds": time.perf_counter() - start, **setting,
                           "evaluations": len(candidates) + len(finalists)})


# --------------------------------------------------------------------------- eval


def run_eval(root: pathlib.Path, config: dict[str, Any], seed: int, resume: bool = False) -> dict[str, Any]:
    from barn_gym.pipeline.table1 import ROWS, combine, evaluate_row, markdown, write_table

    folder = root / "eval"
    folder.mkdir(parents=True, exist_ok=True)
    paths = {stage: need(root, stage, "policy.msgpack") for stage in ("pt", "rc", "pt2")}
    # The fixed row when the fixed stage ran (it is not one of the paper's).
    fixed = (json.loads(need(root, "fixed", "setting.json").read_text())["params"]
             if stage_done(root / "fixed") else None)
    rows_to_run = [r for r in ROWS if r[1] != "fixed" or fixed is not None]
    start = time.perf_counter()
    rows: dict[str, dict[str, float]] = {}
    progress = bar(len(rows_to_run), f"eval: Table I on {config['eval']['world_set']}", "row")
    for method, tuning, compensation in rows_to_run:
        progress.set_postfix(row=method)
        rows[method] = evaluate_row(method, paths.get(tuning) if tuning else None,
                                    paths[compensation] if compensation else None,
                                    folder / f"{method.replace('+', '_')}.json", config["run"], config["eval"], seed,
                                    params=fixed if tuning == "fixed" else None)
        progress.update(1)
    progress.close()
    (folder / "rows.json").write_text(json.dumps(rows, indent=2) + "\n")
    table = combine([rows], config["run"], config["eval"], [seed])
    write_table(table, folder)
    print(markdown(table), flush=True)
    return finish(folder, {"stage": "eval", "seconds": time.perf_counter() - start, "rows": rows})


RUNNERS = {"vae": run_vae, "fixed": run_fixed, "pt": run_pt, "rc": run_rc, "pt2": run_pt2, "eval": run_eval}
