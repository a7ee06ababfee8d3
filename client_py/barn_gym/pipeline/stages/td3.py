"""The TD3 stages (pt, rc, pt2): TD3 on one face with the other layer frozen in the engine,
the policy exported in POLICY.md form and checked through the engine. Each stage is a
variant, written as data: the face it trains on, the controller under it, the frozen policy
it runs with (and which stage made it), the weights it starts from, the face options it sets,
and the starts its actor may take.

A stage validates the whole stack on held-out training worlds as it trains (when its
validate_every is set) and exports the best validated policy (select = best); it checkpoints
every run.checkpoint_minutes, and a killed stage goes on from there (--resume).
"""

from __future__ import annotations

import copy
import dataclasses
import json
import pathlib
import shutil
import time
from typing import Any

import numpy as np
import torch

from barn_gym.pipeline import features as feat
from barn_gym.pipeline.action_map import ActionMap
from barn_gym.pipeline.config import Config, Td3Settings, TuningStageSettings
from barn_gym.pipeline.envs import (
    COMPENSATION_ID,
    COMPENSATION_POLICY_KEYS,
    TUNING_ID,
    TUNING_POLICY_KEYS,
    face_config,
    make_env,
    scan_spec_of,
)
from barn_gym.pipeline.export import policy_bytes
from barn_gym.pipeline.policy_check import check_outputs, engine_outputs, max_difference
from barn_gym.pipeline.progress import log_line
from barn_gym.pipeline.stages.common import finish, load_encoder, need

SELECTED_MODEL = "policy_model.zip"  # the SB3 model whose actor policy.msgpack holds


@dataclasses.dataclass(frozen=True)
class Td3Variant:
    """What distinguishes one TD3 stage from another."""

    face: str  # "tuning" or "compensation": the face it trains on, the role of its policy
    controller: str | None  # the tuning face's controller under it (None: the compensation face)
    frozen: dict[str, str]  # role -> the stage whose policy.msgpack runs frozen in the engine
    starts_from: str | None  # the stage whose selected SB3 model it starts from
    face_keys: tuple[str, ...]  # the stage's settings that configure its face

    @property
    def env_id(self) -> str:
        return TUNING_ID if self.face == "tuning" else COMPENSATION_ID


TUNING_FACE_KEYS = ("observe", "stuck_seconds", "timeout_terminates", "r_arrival", "r_collision", "w_progress",
                    "step_penalty")
COMPENSATION_FACE_KEYS = ("w_effort", "reward_pose", "w_progress", "feedback_without_band")
VARIANTS = {
    "pt": Td3Variant("tuning", "fc10", {}, None, TUNING_FACE_KEYS),
    "rc": Td3Variant("compensation", None, {"tuning": "pt"}, None, COMPENSATION_FACE_KEYS),
    "pt2": Td3Variant("tuning", "rc50", {"compensation": "rc"}, "pt", TUNING_FACE_KEYS),
}


def fixed_action(root: pathlib.Path) -> list[float]:
    """The fixed stage's setting as the tuning face's action."""
    return [float(a) for a in json.loads(need(root, "fixed", "setting.json").read_text())["action"]]


def action_map_of(root: pathlib.Path, settings: Td3Settings) -> ActionMap | None:
    """A residual tuner's map from its outputs to the face's actions (around the fixed
    setting); None for an absolute one and for the compensation stage."""
    if getattr(settings, "action", "absolute") != "residual":
        return None
    assert isinstance(settings, TuningStageSettings)
    return ActionMap.residual(fixed_action(root), settings.residual_scale)


def initial_action(root: pathlib.Path, settings: Td3Settings, action_size: int) -> list[float] | None:
    """The output the actor starts at in every state, as the stage's init asks: the fixed
    stage's setting (pt, init = fixed; a residual tuner's zero), no feedback (rc, init =
    zero); None: TD3's own start."""
    init = getattr(settings, "init", "random")
    if init == "fixed":
        return [0.0] * action_size if action_map_of(root, settings) else fixed_action(root)
    if init == "zero":
        return [0.0] * action_size
    return None


def run(stage: str, root: pathlib.Path, config: Config, seed: int, resume: bool = False) -> dict[str, Any]:
    from barn_gym.pipeline.td3_stage import train_td3
    from barn_gym.pipeline.validation import Validator

    variant = VARIANTS[stage]
    folder = root / stage
    folder.mkdir(parents=True, exist_ok=True)
    run_settings, settings = config.run, config.td3(stage)
    encoder, laser_clip, beams = load_encoder(root)
    frozen_paths = {role: need(root, source, "policy.msgpack") for role, source in variant.frozen.items()}
    init_from = need(root, variant.starts_from, SELECTED_MODEL) if variant.starts_from else None
    policies = {role: path.read_bytes() for role, path in frozen_paths.items()}
    extra: dict[str, Any] = {"controller": variant.controller} if variant.controller else {}
    critic_only: list[str] = list(getattr(settings, "critic_observe", []))
    for key in variant.face_keys:
        value = getattr(settings, key)
        if key == "observe":
            value = list(value) + critic_only  # the face sends both; the actor reads its own
            if not value:
                continue  # (an empty list would carry no element type)
        extra[key] = value
    start = time.perf_counter()
    raw_env = make_env(variant.env_id, settings.envs, run_settings, policies, **extra)
    try:
        face_beams, face_clip = scan_spec_of(raw_env.venv)
        if variant.face == "tuning":
            fc = face_config(raw_env, TUNING_POLICY_KEYS)
            assert isinstance(settings, TuningStageSettings)
            # The exported policy records the actor's observation keys, not the critics'.
            fc.pop("observe", None)
            if settings.observe:
                fc["observe"] = list(settings.observe)
            inputs = feat.tuning_inputs(laser_clip, beams, settings.observe, len(fc["tuned_params"]))
            critic_inputs = feat.tuning_extras(critic_only, len(fc["tuned_params"]))
        else:
            fc = face_config(raw_env, COMPENSATION_POLICY_KEYS)
            inputs = feat.compensation_inputs(laser_clip, beams)
            critic_inputs = []
        if abs(face_clip - laser_clip) > 1e-9 or face_beams != beams:
            raise ValueError(f"the face's scan ({face_beams} beams clipped at {face_clip} m) is not the one the VAE "
                             f"was trained on ({beams} beams at {laser_clip} m)")
        features = feat.FeatureEncoder(inputs, encoder)  # the actor's (and the exported policy's)
        # What the learner sees: the actor's features, then the critics' own (critic_observe).
        learner_features = feat.FeatureEncoder(inputs + critic_inputs, encoder) if critic_inputs else features
        action_map = action_map_of(root, settings)
        # The controller's 0.1 s windows are the paper's fixed-length episodes (see
        # FeatureVecEnv); the tuning face's ends are the judge's (and the stuck ending).
        venv = feat.FeatureVecEnv(raw_env, learner_features, fixed_length_episodes=variant.face == "compensation",
                                  action_map=action_map)

        def export(actor: torch.nn.Sequential) -> bytes:
            return policy_bytes(variant.face, fc, inputs, encoder, copy.deepcopy(actor).cpu().eval(), action_map)

        validator = None
        if settings.validate_every > 0:
            validator = Validator(stage, variant.face, run_settings, config.validate, seed, frozen_paths, folder)
        best: bytes | None = None
        actor: torch.nn.Sequential
        if settings.algo == "torchrl":
            from barn_gym.pipeline.torchrl_td3 import train_torchrl_td3

            actor, report, check_inputs = train_torchrl_td3(stage, venv, settings, seed, folder)
        else:
            shape = venv.action_space.shape
            assert shape is not None  # both faces' actions are Boxes
            init_action = initial_action(root, settings, int(np.prod(shape)))
            model, report, check_inputs, best = train_td3(stage, venv, settings, run_settings, seed, folder,
                                                          init_from, validator, export, resume, init_action,
                                                          actor_features=features.size)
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
    data = policy_bytes(variant.face, fc, inputs, encoder, actor, action_map)
    if best is not None and data != best:
        raise RuntimeError(f"{stage}: the best checkpoint's weights do not export to the validated policy")

    # The check runs the actor's inputs alone (the critics' extras were recorded beside them).
    actor_keys = {feat.obs_name(spec.key) for spec in inputs}
    check_inputs = {key: value for key, value in check_inputs.items() if key in actor_keys}
    exact_features, exact_actor = features.exact(), copy.deepcopy(actor).double()

    def mapped(outputs: np.ndarray) -> np.ndarray:
        return outputs if action_map is None else action_map.raw(outputs)

    @torch.no_grad()
    def exact_forward(obs: dict[str, Any]) -> np.ndarray:
        return mapped(exact_actor(torch.from_numpy(exact_features(obs))).numpy())

    @torch.no_grad()
    def float32_forward(obs: dict[str, Any]) -> np.ndarray:
        return mapped(actor(torch.from_numpy(features(obs))).numpy())

    got = engine_outputs(data, check_inputs)
    difference = check_outputs(got, exact_forward(check_inputs), f"{stage} policy")
    float32_difference = max_difference(got, float32_forward(check_inputs))
    (folder / "policy.msgpack").write_bytes(data)
    np.savez_compressed(folder / "check_inputs.npz", **check_inputs)  # type: ignore[arg-type]
    from barn_gym.pipeline.plots import learning_curve, validation_curve

    learning_curve(folder / "curve.csv", folder / "curve.png", stage)
    if (folder / "validation.csv").is_file():
        validation_curve(folder / "validation.csv", folder / "validation.png", stage, config.validate.world_set)
    seconds = time.perf_counter() - start
    selected = report.get("selected")
    chosen = (f"; exported the best validated checkpoint (at {int(selected['env_steps'])} env steps: success "
              f"{selected['success']:.3f}, score {selected['score']:.3f} on {config.validate.world_set})"
              if selected else "")
    log_line(f"{stage}: {report['env_steps']} env steps, {report['gradient_steps']} gradient steps in "
             f"{report['seconds']:.0f} s ({report['env_steps_per_second']:.0f} env steps/s, "
             f"{report['gradient_steps_per_second']:.0f} gradient steps/s), {report['episodes']} episodes; "
             f"policy check max |PyTorch (float64) - C++| {difference:.2e} on "
             f"{len(next(iter(check_inputs.values())))} inputs (PyTorch float32: {float32_difference:.2e})"
             + chosen)
    return finish(folder, {"stage": stage, "seconds": seconds, "algo": settings.algo, **report,
                           "policy_check_max_abs_difference": difference,
                           "float32_pytorch_vs_engine_max_abs_difference": float32_difference,
                           "policy_check_inputs": int(len(next(iter(check_inputs.values()))))})
