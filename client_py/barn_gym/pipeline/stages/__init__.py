"""The stages of the seed paper's method, one row each: its name, the config sections it
reads, the earlier stages whose artefacts it needs, the world sets it runs on, the module
that runs it and the line the run's summary gives it. The order of the stages, the first
stage that reads a section (what a config change makes barn-train redo), the runners and the
summary all come from this table; each stage's code is a module of this package.

  vae   scans from the default stack driving over the configured world sets -> the VAE;
        encoder.msgpack: the scan input with the encoder (mean path), POLICY.md form
  fixed the best constant setting of the tuned parameters on training worlds (CMA-ES through
        barn-eval): the floor a learned tuner must beat -> setting.json
  headroom  what a per-world choice of constant gains over the best one on the validation
        worlds, chosen and scored on different runs: the bar a learned tuner is judged
        against -> headroom.json, candidates.json
  pt    TD3 on barn_gym/Tuning-v0 (controller fc10), state = the scan latent -> policy.msgpack
  rc    TD3 on barn_gym/Compensation-v0 under the frozen pt policy -> policy.msgpack
  pt2   TD3 on the tuning face with controller rc50 (the frozen rc policy), from pt's weights
  eval  Table I through barn-eval with the frozen policies (and the fixed setting)

A stage reads its inputs from the earlier stages' folders and writes its artefacts under
DIR/<stage>/, `stage.json` last (a stage is done when its stage.json exists). Importing this
table needs none of the training packages: a stage's module is imported when it runs.
"""

from __future__ import annotations

import dataclasses
import importlib
import pathlib
from collections.abc import Callable
from typing import Any

from barn_gym.pipeline.config import SECTIONS, Config, ConfigError

Record = dict[str, Any]
# A stage module's run(stage, root, config, seed, resume): the stage's record (stage.json).
Runner = Callable[[str, pathlib.Path, Config, int, bool], Record]


@dataclasses.dataclass(frozen=True)
class Stage:
    name: str
    sections: tuple[str, ...]  # the config sections it reads
    needs: tuple[str, ...]  # the stages whose artefacts it reads (eval: fixed only when it ran)
    # The world-set keys (section, key) it runs on; [validate]'s only when it validates.
    world_sets: tuple[tuple[str, str], ...]
    module: str  # barn_gym.pipeline.stages.<module>, with run(stage, root, config, seed, resume)
    summary: Callable[[Record], str]  # the stage's "check / figure" in the run's summary

    def run(self, root: pathlib.Path, config: Config, seed: int, resume: bool = False) -> Record:
        """Runs the stage into root/<name>/ (its module imported now)."""
        runner: Runner = importlib.import_module(f"barn_gym.pipeline.stages.{self.module}").run
        return runner(self.name, root, config, seed, resume)

    def validates(self, config: Config) -> bool:
        """Whether the stage runs on [validate]'s worlds with this config."""
        if self.name in ("fixed", "headroom"):
            return True
        return self.name in ("pt", "rc", "pt2") and config.td3(self.name).validate_every > 0


def _vae_summary(r: Record) -> str:
    return (f"held-out RMSE {r['held_out_rmse_m']:.4f} m over {r['held_out_scans']} scans; "
            f"encoder |PyTorch - C++| {r['encoder_check_max_abs_difference']:.1e}")


def _fixed_summary(r: Record) -> str:
    v: dict[str, Any] = r.get("validation_fresh") or r["validation"]  # on fresh runs, where measured
    return (f"settings evaluated; the best on {r['validation_world_set']}: success {v['success']:.3f}, time "
            f"{v['time']:.1f} s, score {v['score']:.3f}")


def _headroom_summary(r: Record) -> str:
    constant, per_world, shrunk = r["held_out"]
    return (f"held out on {r['world_set']}: best constant {constant['score']:.3f}, per-world "
            f"{per_world['score']:.3f} ({per_world['paired_difference']:+.3f} ± {per_world['paired_se']:.3f}), "
            f"shrunk {shrunk['score']:.3f} ({shrunk['paired_difference']:+.3f} ± {shrunk['paired_se']:.3f})")


def _td3_summary(r: Record) -> str:
    return (f"policy |PyTorch - C++| {r['policy_check_max_abs_difference']:.1e} on {r['policy_check_inputs']} "
            "inputs")


def _eval_summary(r: Record) -> str:
    return "Table I"


_TD3_WORLD_SETS = (("run", "world_set"), ("validate", "world_set"))
STAGES: tuple[Stage, ...] = (
    Stage("vae", ("run", "vae"), (), (("vae", "world_sets"),), "vae", _vae_summary),
    Stage("fixed", ("run", "fixed", "validate"), (), (("fixed", "world_set"), ("validate", "world_set")),
          "fixed", _fixed_summary),
    Stage("headroom", ("run", "headroom", "validate"), ("fixed",), (("validate", "world_set"),), "headroom",
          _headroom_summary),
    Stage("pt", ("run", "pt", "validate"), ("vae", "fixed"), _TD3_WORLD_SETS, "td3", _td3_summary),
    Stage("rc", ("run", "rc", "validate"), ("vae", "pt"), _TD3_WORLD_SETS, "td3", _td3_summary),
    Stage("pt2", ("run", "pt2", "validate"), ("vae", "fixed", "rc", "pt"), _TD3_WORLD_SETS, "td3", _td3_summary),
    Stage("eval", ("run", "eval", "headroom"), ("pt", "rc", "pt2", "fixed", "headroom"), (("eval", "world_set"),),
          "eval",
          _eval_summary),
)
NAMES = tuple(stage.name for stage in STAGES)
BY_NAME = {stage.name: stage for stage in STAGES}
# The first stage that reads each config section: a change there invalidates that stage
# and every later one (each stage builds on the ones before it).
FIRST_STAGE_READING = {section: next(s.name for s in STAGES if section in s.sections)
                       for section in dict.fromkeys(sec for s in STAGES for sec in s.sections)}


def parse_stages(text: str) -> list[str]:
    """The stages --stages names, in the method's order; ConfigError names a wrong one."""
    named = [s.strip() for s in text.split(",") if s.strip()]
    unknown = [s for s in named if s not in NAMES]
    if unknown or not named:
        raise ConfigError(f"--stages: unknown stage {unknown[0]!r} (stages: {','.join(NAMES)})"
                          if unknown else "--stages: no stage named")
    return [s for s in NAMES if s in named]


def world_set_keys(config: Config, stages: list[str]) -> list[tuple[str, str]]:
    """The world-set keys the given stages run on with this config (each once, in the
    sections' order)."""
    found: dict[tuple[str, str], None] = {}
    for name in stages:
        stage = BY_NAME[name]
        for key in stage.world_sets:
            if key[0] == "validate" and not stage.validates(config):
                continue
            found[key] = None
    order = list(SECTIONS)
    return sorted(found, key=lambda key: order.index(key[0]))


def summary(records: dict[str, Record], seed: int) -> str:
    """One line per stage: wall time, steps and rates, the stage's check."""
    lines = [f"seed {seed}: {'stage':<8} {'wall s':>8} {'env steps':>10} {'env st/s':>9} {'grad steps':>10} "
             f"{'grad st/s':>9}  check / figure"]
    for name, r in records.items():
        if name in ("fixed", "headroom"):
            counts = f"{r['evaluations']:>10} {'':>9} {'':>10} {'':>9}"
        elif name == "vae":
            counts = f"{r['scans']:>10} {'':>9} {'':>10} {'':>9}"
        elif "env_steps" in r:
            counts = (f"{r['env_steps']:>10} {r['env_steps_per_second']:>9.0f} {r['gradient_steps']:>10} "
                      f"{r['gradient_steps_per_second']:>9.0f}")
        else:
            counts = f"{'':>10} {'':>9} {'':>10} {'':>9}"
        lines.append(f"seed {seed}: {name:<8} {r['seconds']:>8.0f} {counts}  {BY_NAME[name].summary(r)}")
    return "\n".join(lines)
