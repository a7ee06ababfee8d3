"""barn-train: runs the seed paper's stages in order, each into DIR/<stage>/, skipping a
stage that is already done (its stage.json exists) unless --force. With --seeds the whole
pipeline runs once per seed into DIR/seed-<S>/ and DIR/table1.{md,json,png} reports every
Table I cell as mean ± std over the seeds."""

from __future__ import annotations

import argparse
import difflib
import json
import os
import pathlib
import shutil
import sys
import time
from collections.abc import Sequence
from typing import Any

from barn_gym.errors import ServerNotFound
from barn_gym.pipeline import config as cfg
from barn_gym.pipeline import stages as stage_table

SAVED_CONFIG = "config.toml"


def parse_seeds(text: str) -> list[int]:
    try:
        seeds = [int(s) for s in text.split(",") if s.strip()]
    except ValueError:
        raise cfg.ConfigError(f"--seeds: expected comma-separated whole numbers, got {text!r}") from None
    if not seeds or len(set(seeds)) != len(seeds) or min(seeds) < 0:
        raise cfg.ConfigError(f"--seeds: expected distinct non-negative seeds, got {text!r}")
    return seeds


def redo_hint(saved_text: str, config: cfg.Config) -> str:
    """`--force --stages ...` for the stages a config change affects (all of them when the
    saved config cannot be read)."""
    try:
        saved = cfg.tomllib.loads(saved_text)
    except cfg.tomllib.TOMLDecodeError:
        return "--force to redo its stages"
    current = {name: cfg.as_dict(config.section(name)) for name in cfg.SECTIONS}
    changed = [section for section in current if saved.get(section) != current[section]]
    changed += [section for section in saved if section not in current]
    firsts = [stage_table.NAMES.index(stage_table.FIRST_STAGE_READING[s]) for s in changed
              if s in stage_table.FIRST_STAGE_READING]
    if not firsts:
        return "--force to redo its stages"
    stages = stage_table.NAMES[min(firsts):]
    sections = ", ".join(f"[{s}]" for s in changed)
    return f"--force --stages {','.join(stages)} to redo what {sections} changes"


def prepare_folder(root: pathlib.Path, config: cfg.Config, resume: bool, force: bool) -> None:
    """A new run folder, or an earlier run's with the same config when resuming; refuses to
    mix the artefacts of two configs."""
    saved = root / SAVED_CONFIG
    text = cfg.to_toml(config)
    if saved.exists():
        if saved.read_text() != text and not force:
            raise cfg.ConfigError(f"{root} holds a run of another config ({saved}); use a new --out, "
                                  f"or {redo_hint(saved.read_text(), config)} with this config")
        if not resume and not force:
            raise cfg.ConfigError(f"{root} holds an earlier run: --resume to continue it (finished stages are "
                                  "skipped), --force to redo the stages")
    elif root.exists() and any(root.iterdir()) and not force:
        raise cfg.ConfigError(f"{root} exists and is not a barn-train run folder; choose another --out")
    root.mkdir(parents=True, exist_ok=True)
    saved.write_text(text)


def run_pipeline(root: pathlib.Path, config: cfg.Config, stages: list[str], seed: int,
                 force: bool, resume: bool = False) -> dict[str, Any]:
    from barn_gym.pipeline.stages.common import stage_done

    records = {}
    for stage in stages:
        folder = root / stage
        if stage_done(folder) and not force:
            print(f"barn-train: {stage} is done ({folder / 'stage.json'}): skipped", file=sys.stderr, flush=True)
            records[stage] = json.loads((folder / "stage.json").read_text())
            continue
        from barn_gym.pipeline.td3_stage import CHECKPOINT

        going_on = resume and not force and (folder / CHECKPOINT / "state.pkl").is_file()
        if folder.exists() and not going_on:
            shutil.rmtree(folder)  # a half-finished (without a checkpoint) or forced stage starts clean
        print(f"barn-train: {stage} (seed {seed}) -> {folder}" + (" (going on from its checkpoint)"
                                                                 if going_on else ""), file=sys.stderr, flush=True)
        records[stage] = stage_table.BY_NAME[stage].run(root, config, seed, going_on)
        print(f"barn-train: {stage} done in {records[stage]['seconds']:.0f} s", file=sys.stderr, flush=True)
    summary = stage_table.summary(records, seed)
    (root / "stages.txt").write_text(summary + "\n")
    print(summary, flush=True)
    return records


def aggregate(out: pathlib.Path, config: cfg.Config, seeds: list[int]) -> None:
    from barn_gym.pipeline.table1 import combine, markdown, write_table

    per_seed = []
    for seed in seeds:
        rows = out / f"seed-{seed}" / "eval" / "rows.json"
        if not rows.is_file():
            return  # eval did not run for every seed: no combined table
        per_seed.append(json.loads(rows.read_text()))
    table = combine(per_seed, config.run, config.eval, seeds)
    write_table(table, out)
    print(f"\nTable I over seeds {', '.join(map(str, seeds))} (mean ± std):\n{markdown(table)}", flush=True)


TRAINING_PACKAGES = ("torch", "stable_baselines3", "tqdm", "tensorboard", "matplotlib")


def missing_training_packages() -> list[str]:
    """The training extra's packages that are not installed (checked before anything is
    written: `pip install barn-gym` without [train] installs barn-train too)."""
    import importlib.util

    return [name for name in TRAINING_PACKAGES if importlib.util.find_spec(name) is None]


def main(argv: Sequence[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="barn-train", description=__doc__.split("\n\n")[0])
    parser.add_argument("config", help="the TOML config (e.g. the package's configs/demo.toml or paper.toml, "
                        "or 'demo' / 'paper' / 'dyna' / 'applr' for those)")
    parser.add_argument("--out", default="out/train", help="the run folder (default: out/train)")
    parser.add_argument("--stages", default=",".join(stage_table.NAMES), help="comma-separated subset of "
                        f"{','.join(stage_table.NAMES)} (run in that order)")
    seeds = parser.add_mutually_exclusive_group()
    seeds.add_argument("--seed", type=int, default=0, help="the run's seed")
    seeds.add_argument("--seeds", help="comma-separated seeds: the pipeline once per seed, Table I as mean ± std")
    parser.add_argument("--resume", action="store_true", help="continue the run in --out, skipping finished stages")
    parser.add_argument("--force", action="store_true", help="redo the selected stages even where they are done")
    args = parser.parse_args(argv)
    missing = missing_training_packages()
    if missing:
        raise SystemExit(f"barn-train needs the client's training extra (missing: {', '.join(missing)}): "
                         "pip install 'barn-gym[train]' (or ./client_py[train] from a checkout); nothing was "
                         "written")
    try:
        path = cfg.builtin(args.config) if args.config in cfg.BUILTIN_CONFIGS else pathlib.Path(args.config)
        if not path.exists():
            close = difflib.get_close_matches(args.config, cfg.BUILTIN_CONFIGS, n=1)
            if close:
                raise cfg.ConfigError(f"{args.config}: no such config file; did you mean the shipped "
                                      f"'{close[0]}'?")
        config = cfg.load(path)
        stages = stage_table.parse_stages(args.stages)
        seed_list = parse_seeds(args.seeds) if args.seeds else [args.seed]
        if args.seed < 0:
            raise cfg.ConfigError(f"--seed: expected a non-negative seed, got {args.seed}")
        out = pathlib.Path(args.out)
        cfg.check_world_sets(config, str(path), stage_table.world_set_keys(config, stages))
        prepare_folder(out, config, args.resume, args.force)
    except cfg.ConfigError as error:
        raise SystemExit(f"barn-train: {error}") from error
    except ServerNotFound as error:
        raise SystemExit(f"barn-train: {error}") from error
    import torch

    torch.set_num_threads(config.run.torch_threads)
    if config.run.data_dir:
        os.environ.setdefault("BARN_DATA_DIR", config.run.data_dir)
    from barn_gym.errors import BarnGymError
    from barn_gym.pipeline.policy_check import PolicyMismatch
    from barn_gym.pipeline.stages.common import StageInputMissing

    start = time.perf_counter()
    try:
        if args.seeds:
            for seed in seed_list:
                root = out / f"seed-{seed}"
                prepare_folder(root, config, True, args.force)
                run_pipeline(root, config, stages, seed, args.force, args.resume)
            aggregate(out, config, seed_list)
        else:
            run_pipeline(out, config, stages, args.seed, args.force, args.resume)
    except (BarnGymError, PolicyMismatch, StageInputMissing, cfg.ConfigError, ValueError, RuntimeError) as error:
        raise SystemExit(f"barn-train: {error}") from error
    print(f"barn-train: done in {time.perf_counter() - start:.0f} s; artefacts in {out}", file=sys.stderr)


if __name__ == "__main__":
    main()
