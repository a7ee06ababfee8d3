#!/usr/bin/env python3
"""What overlapping env collection with learning buys barn-train: the three TD3 stages of a
config (configs/paper.toml by default) for a short budget, with run.overlap on and off
taken in turn, the same seed and VAE; env steps/s and gradient steps/s of each from its
stage.json (validation off, so that only collection and learning are timed).

  BARN_DATA_DIR=... .venv/bin/python benchmarks/train_overlap_bench.py [--config paper]
      [--pt-steps 6000] [--rc-steps 40000] [--pt2-steps 4000] [--rounds 2] [--out FILE]

Run it on an otherwise idle machine: both modes share the same two cores."""

from __future__ import annotations

import argparse
import json
import pathlib
import statistics
import sys
import tempfile

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from bench_report import emit  # noqa: E402

from barn_gym.pipeline import cli  # noqa: E402
from barn_gym.pipeline import config as cfg  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", default="paper", help="a config file, or demo / paper")
    parser.add_argument("--pt-steps", type=int, default=6000)
    parser.add_argument("--rc-steps", type=int, default=40000)
    parser.add_argument("--pt2-steps", type=int, default=4000)
    parser.add_argument("--rounds", type=int, default=2, help="runs of each mode, taken in turn")
    parser.add_argument("--out", help="also write the table to this file")
    args = parser.parse_args()
    if min(args.pt_steps, args.rc_steps, args.pt2_steps, args.rounds) < 1:
        parser.error("steps and rounds must be positive")
    path = cfg.builtin(args.config) if args.config in ("demo", "paper") else pathlib.Path(args.config)
    base = cfg.load(path)
    steps = {"pt": args.pt_steps, "rc": args.rc_steps, "pt2": args.pt2_steps}
    for stage, n in steps.items():
        base = cfg.replaced(base, stage, steps=n, validate_every=0,
                            learning_starts=min(base.td3(stage).learning_starts, n // 4))
    base = cfg.replaced(base, "pt", init="random")  # the fixed stage is not run: it times nothing of the overlap
    base = cfg.replaced(base, "vae", scans=min(base.vae.scans, 2000), epochs=min(base.vae.epochs, 5))
    rates: dict[tuple[str, bool], list[tuple[float, float]]] = {}
    with tempfile.TemporaryDirectory(prefix="barn-overlap-bench-") as scratch:
        root = pathlib.Path(scratch)
        (root / "vae.toml").write_text(cfg.to_toml(base))
        cli.main([str(root / "vae.toml"), "--out", str(root / "vae"), "--stages", "vae"])
        for round_ in range(args.rounds):
            for overlap in (True, False):
                config = cfg.replaced(base, "run", overlap=overlap)
                out = root / f"run-{round_}-{overlap}"
                out.mkdir()
                (out / "vae").symlink_to(root / "vae" / "vae", target_is_directory=True)
                (root / "c.toml").write_text(cfg.to_toml(config))
                cli.main([str(root / "c.toml"), "--out", str(out), "--stages", "pt,rc,pt2", "--force"])
                for stage in steps:
                    record = json.loads((out / stage / "stage.json").read_text())
                    rates.setdefault((stage, overlap), []).append(
                        (record["env_steps_per_second"], record["gradient_steps_per_second"]))
    lines = [f"barn-train TD3 stages, overlap on and off in turn ({args.rounds} rounds, medians); "
             f"config {path.name}, steps pt {args.pt_steps}, rc {args.rc_steps}, pt2 {args.pt2_steps}",
             f"{'stage':<5} {'overlap':>8} {'env steps/s':>12} {'grad steps/s':>13}"]
    for stage in steps:
        for overlap in (True, False):
            env = statistics.median(r[0] for r in rates[(stage, overlap)])
            grad = statistics.median(r[1] for r in rates[(stage, overlap)])
            lines.append(f"{stage:<5} {'on' if overlap else 'off':>8} {env:>12.1f} {grad:>13.1f}")
        on = statistics.median(r[0] for r in rates[(stage, True)])
        off = statistics.median(r[0] for r in rates[(stage, False)])
        lines.append(f"{stage:<5} {'on/off':>8} {on / off:>12.2f}")
    emit(lines, args.out)


if __name__ == "__main__":
    main()
