#!/usr/bin/env python3
"""The switch test: can a change of the tuned setting shortly before a run fails rescue it,
more often than a change too small to matter does?

A scene-aware tuner can only beat the best constant where a different setting, chosen from
what the robot sees, turns a failure into a success. This measures that directly, with an
oracle's knowledge of which runs fail and when, which no tuner has (so it bounds what any
tuner of these parameters could gain by acting at that moment):

1. Every world of `--worlds` runs `--runs` times with the constant setting (a fixed stage's
   `setting.json`) through the tuning face; the face is deterministic in its seed and its
   actions, so a run replays exactly.
2. For every failed run, the moment its last span of infeasible plans began (the first
   1 Hz step from which every later step ends with every local plan infeasible; for a
   collision, the step it happened in), and `--offsets` seconds before it.
3. Each failure is replayed with the constant until that moment, and from there (a) each
   other candidate setting (a headroom stage's `candidates.json`, and with `--extremes` the
   constant with one parameter at a time at either end of its range), and (b) as a control,
   `--controls` copies of the constant moved by `--epsilon` in the action box (random
   signs): a change that leaves the setting what it was but, since the stack is chaotic,
   lets the run's chance play again. The offset `start` switches at the first step: a
   per-run choice of constant.

If the candidates rescue no more failures than the control, the setting at that moment
does not decide the outcome and chance does: nothing a tuner of these parameters sees can
be turned into success there. The rescued fractions are over failures (each failure's mean
over its tries, then the mean over failures, ± the standard error over failures, and the
paired difference candidates - control): the rate a tuner choosing that setting would get.
"any" is whether at least one try succeeded (over as many control tries as candidates): a
choice after the fact, larger the more independent the tries are, and nudges of one
setting are less independent of each other than different settings; it is no rate a tuner
can take.

  BARN_DATA_DIR=... .venv/bin/python benchmarks/switch_rescue.py \\
      --setting RUN/fixed/setting.json --candidates RUN/headroom/candidates.json \\
      [--worlds barn:val] [--runs 10] [--offsets 1,2,4,8] [--out FILE.md] [--json FILE.json]
  .venv/bin/python benchmarks/switch_rescue.py --pool A.json B.json.gz ...   # several runs' failures

Choose nothing on barn:test with it."""

from __future__ import annotations

import argparse
import dataclasses
import json
import pathlib
import re
import subprocess
import sys
import time
from collections.abc import Sequence
from typing import Any

import numpy as np

TUNING_ID = "barn_gym/Tuning-v0"
OUTCOMES = ("success", "collision", "timeout", "time", "score")


@dataclasses.dataclass(frozen=True)
class Job:
    """One episode: `before` for the steps below `switch_step`, `after` from there on."""

    world_index: int
    seed: int
    before: tuple[float, ...]
    after: tuple[float, ...]
    switch_step: int
    label: str = ""

    def action(self, step: int) -> tuple[float, ...]:
        return self.before if step < self.switch_step else self.after


@dataclasses.dataclass
class Result:
    job: Job
    outcome: dict[str, Any]
    stuck_for: list[float]  # info:stuck_for at the end of every step (s)


def ends_in_loop(result: Result) -> bool:
    """Whether the run ended with every local plan infeasible for its last second or more
    (the step before the last already ends infeasible)."""
    return not result.outcome["collision"] and len(result.stuck_for) > 1 and result.stuck_for[-2] > 0


def loop_start(result: Result) -> int:
    """The step the run's failure began in: for a collision the last step; for a run that
    ends in the stuck loop the step its last span of infeasible plans began in (the first of
    the steps ending with every plan infeasible up to the end); otherwise the last step."""
    last = len(result.stuck_for) - 1
    if not ends_in_loop(result):
        return last
    start = last - 1
    while start > 0 and result.stuck_for[start - 1] > 0:
        start -= 1
    return start


class EpisodeRunner:
    """Runs jobs on one vector env of the tuning face, each env taking the next job when its
    episode ends (the face resets it at once; the runner then resets it to the job's world
    and seed)."""

    def __init__(self, venv: Any) -> None:
        self.venv = venv
        self.envs = venv.num_envs

    def run(self, jobs: Sequence[Job], progress: str = "") -> list[Result]:
        results: list[Result | None] = [None] * len(jobs)
        queue = list(range(len(jobs)))[::-1]
        current: list[int | None] = [None] * self.envs
        steps = [0] * self.envs
        stuck: list[list[float]] = [[] for _ in range(self.envs)]
        done = 0
        started = time.monotonic()

        def start(envs: list[int]) -> None:
            seeds: list[int | None] = [None] * self.envs
            worlds: list[int | None] = [None] * self.envs
            mask = np.zeros(self.envs, bool)
            for j in envs:
                if not queue:
                    current[j] = None
                    continue
                k = queue.pop()
                current[j], steps[j], stuck[j] = k, 0, []
                seeds[j], worlds[j], mask[j] = jobs[k].seed, jobs[k].world_index, True
            if mask.any():
                self.venv.reset(seed=seeds, options={"reset_mask": mask, "world_index": worlds})

        start(list(range(self.envs)))
        idle = tuple(jobs[0].before) if jobs else ()
        while any(k is not None for k in current):
            actions = np.array([jobs[k].action(steps[j]) if k is not None else idle
                                for j, k in enumerate(current)], np.float32)
            _, _, terminated, truncated, info = self.venv.step(actions)
            ended = []
            for j, k in enumerate(current):
                if k is None:
                    continue
                steps[j] += 1
                if terminated[j] or truncated[j]:
                    final = info["final_info"]
                    stuck[j].append(float(final["stuck_for"][j]))
                    if final.get("episode_lost") is not None and final["episode_lost"][j]:
                        raise RuntimeError(f"job {jobs[k]}: episode lost ({final['episode_lost'][j]})")
                    outcome = {key: _scalar(final[key][j]) for key in OUTCOMES}
                    outcome["world"] = str(final["world"][j])
                    results[k] = Result(jobs[k], outcome, stuck[j])
                    done += 1
                    ended.append(j)
                else:
                    stuck[j].append(float(info["stuck_for"][j]))
            if ended:
                start(ended)
                if progress:
                    rate = done / max(time.monotonic() - started, 1e-9)
                    print(f"\r{progress}: {done}/{len(jobs)} episodes ({rate:.1f}/s)", end="", file=sys.stderr)
        if progress:
            print(file=sys.stderr)
        return [r for r in results if r is not None]


def _scalar(value: Any) -> Any:
    return value.item() if hasattr(value, "item") else value


def to_action(params: dict[str, float], names: Sequence[str], low: Sequence[float],
              high: Sequence[float]) -> tuple[float, ...]:
    """The tuning face's action for a setting (barn_gym.actions' inverse map), its names
    checked against the face's."""
    from barn_gym.actions import action_for

    if set(params) != set(names):
        raise ValueError(f"the setting names {sorted(params)}, the face tunes {list(names)}")
    return tuple(action_for([params[n] for n in names], low, high))


def world_count(world_set: str, data_dir: str | None) -> int:
    from barn_gym.pipeline.tools import find_tool

    tool = find_tool("barn-worlds")
    command = [str(tool), "--worlds", world_set] + (["--data", data_dir] if data_dir else []) + ["check"]
    done = subprocess.run(command, capture_output=True, text=True, check=False)
    match = re.search(r": (\d+) worlds", done.stdout)
    if done.returncode != 0 or not match:
        raise SystemExit(f"switch_rescue: barn-worlds check {world_set}: {done.stderr.strip() or done.stdout.strip()}")
    return int(match.group(1))


def mean_se(values: Sequence[float]) -> tuple[float, float]:
    x = np.asarray(values, float)
    if x.size == 0:
        return float("nan"), float("nan")
    return float(x.mean()), float(x.std(ddof=1) / np.sqrt(x.size)) if x.size > 1 else float("nan")


def summarize(failures: Sequence[Result], replays: dict[tuple[int, str], list[Result]],
              offsets: Sequence[str]) -> list[dict[str, Any]]:
    """Per offset: the candidates' and the control's rescued fractions over failures."""
    rows = []
    for offset in offsets:
        cand, ctrl, cand_any, ctrl_any, diffs = [], [], [], [], []
        for f, _ in enumerate(failures):
            tries = replays.get((f, offset), [])
            c = [r.outcome["success"] for r in tries if r.job.label.startswith("candidate")]
            e = [r.outcome["success"] for r in tries if r.job.label.startswith("control")]
            if not c or not e:
                continue  # the offset reaches before the run's first step
            cand.append(np.mean(c))
            ctrl.append(np.mean(e))
            cand_any.append(float(any(c)))
            ctrl_any.append(float(any(e[:len(c)])))
            diffs.append(np.mean(c) - np.mean(e))
        rows.append({"offset": offset, "failures": len(cand), "candidates": mean_se(cand),
                     "control": mean_se(ctrl), "difference": mean_se(diffs),
                     "candidates_any": mean_se(cand_any), "control_any": mean_se(ctrl_any)})
    return rows


def per_candidate(failures: Sequence[Result], replays: dict[tuple[int, str], list[Result]],
                  offsets: Sequence[str], labels: Sequence[str]) -> dict[str, dict[str, tuple[float, float]]]:
    """Each candidate's rescued fraction per offset, paired against the control's mean."""
    out: dict[str, dict[str, tuple[float, float]]] = {}
    for label in labels:
        out[label] = {}
        for offset in offsets:
            diffs = []
            for f, _ in enumerate(failures):
                tries = replays.get((f, offset), [])
                c = [r.outcome["success"] for r in tries if r.job.label == label]
                e = [r.outcome["success"] for r in tries if r.job.label.startswith("control")]
                if c and e:
                    diffs.append(c[0] - np.mean(e))
            out[label][offset] = mean_se(diffs)
    return out


def pooled(records: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
    """Per moment, over the failures of several runs' --json records (their own seeds or
    settings): each failure's candidate and control rates, then the means and the paired
    difference over all the failures."""
    rates: dict[str, list[tuple[float, float]]] = {}
    for record in records:
        tries: dict[tuple[int, str], tuple[list[bool], list[bool]]] = {}
        for replay in record["replays"]:
            candidates, controls = tries.setdefault((replay["failure"], replay["offset"]), ([], []))
            (candidates if replay["label"].startswith("candidate") else controls).append(bool(replay["success"]))
        for (_, offset), (candidates, controls) in tries.items():
            if candidates and controls:
                rates.setdefault(offset, []).append((float(np.mean(candidates)), float(np.mean(controls))))
    order = ["start"] + sorted((o for o in rates if o != "start"), key=lambda o: int(o.split()[0]))
    return [{"offset": o, "failures": len(rates[o]), "candidates": mean_se([c for c, _ in rates[o]]),
             "control": mean_se([e for _, e in rates[o]]), "difference": mean_se([c - e for c, e in rates[o]])}
            for o in order if o in rates]


def pooled_per_candidate(records: Sequence[dict[str, Any]]) -> dict[str, dict[str, tuple[float, float]]]:
    """Each candidate's rate minus the control's, per moment, over the failures of records
    that share their candidates (the labels then name the same settings)."""
    diffs: dict[str, dict[str, list[float]]] = {}
    for record in records:
        controls: dict[tuple[int, str], list[bool]] = {}
        for replay in record["replays"]:
            if replay["label"].startswith("control"):
                controls.setdefault((replay["failure"], replay["offset"]), []).append(bool(replay["success"]))
        for replay in record["replays"]:
            key = (replay["failure"], replay["offset"])
            if replay["label"].startswith("candidate") and controls.get(key):
                diffs.setdefault(replay["label"], {}).setdefault(replay["offset"], []).append(
                    float(replay["success"]) - float(np.mean(controls[key])))
    return {label: {o: mean_se(v) for o, v in by.items()} for label, by in diffs.items()}


def base_lines(path: pathlib.Path, record: dict[str, Any]) -> list[str]:
    """What a record's runs of the constant say: where its failures fall, how the failing
    worlds do in their other runs, how many successes already score BARN's maximum."""
    base = record["base"]
    failures = [b for b in base if not b["success"]]
    per_world: dict[int, int] = {}
    for b in failures:
        per_world[b["world_index"]] = per_world.get(b["world_index"], 0) + 1
    others = [float(np.mean([o["success"] for o in base if o["world_index"] == b["world_index"]
                             and o["seed"] != b["seed"]] or [np.nan])) for b in failures]
    top = [b["score"] >= 0.5 - 1e-6 for b in base if b["success"]]
    return [f"- {path.name}: success {np.mean([b['success'] for b in base]):.3f} ({len(base)} runs); "
            f"{len(failures)} failures on {len(per_world)} worlds "
            f"({', '.join(str(n) for n in sorted(per_world.values(), reverse=True))}); those worlds' other runs "
            f"succeed in {np.nanmean(others) if others else float('nan'):.3f} (mean over the failures); "
            f"{np.mean(top) if top else float('nan'):.3f} of the successes score BARN's maximum 0.5"]


def read_record(path: pathlib.Path) -> dict[str, Any]:
    import gzip

    opener = gzip.open if path.suffix == ".gz" else open
    try:
        with opener(path, "rt") as file:
            record = json.load(file)
        record["replays"], record["base"]  # noqa: B018  (what a --json record holds)
    except (OSError, ValueError, KeyError, TypeError) as error:
        raise SystemExit(f"switch_rescue: --pool {path}: not a --json record of this script ({error})") from None
    return record


def fmt(pair: tuple[float, float], signed: bool = False) -> str:
    m, s = pair
    return f"{m:+.3f} ± {s:.3f}" if signed else f"{m:.3f} ± {s:.3f}"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--setting", type=pathlib.Path, help="a fixed stage's setting.json")
    parser.add_argument("--candidates", type=pathlib.Path, help="a headroom stage's candidates.json")
    parser.add_argument("--extremes", action="store_true", help="candidates also: the constant with one "
                        "parameter at a time at the low or the high end of its range")
    parser.add_argument("--worlds", default="barn:val")
    parser.add_argument("--runs", type=int, default=10, help="runs of the constant per world")
    parser.add_argument("--seed", type=int, default=0, help="run r of world w has seed seed * 10^6 + w * 1000 + r")
    parser.add_argument("--offsets", default="1,2,4,8", help="seconds before the failure began (and always start)")
    parser.add_argument("--controls", type=int, default=0, help="control tries per failure (default: as many "
                        "as the other candidates)")
    parser.add_argument("--epsilon", type=float, default=1e-3, help="the control's move in action units")
    parser.add_argument("--planner", default="teb", choices=("teb", "dwa"))
    parser.add_argument("--profile", default="gazebo", choices=("gazebo", "ideal"))
    parser.add_argument("--envs", type=int, default=8)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--data-dir", default=None)
    parser.add_argument("--out", type=pathlib.Path, help="write the table here (markdown)")
    parser.add_argument("--json", type=pathlib.Path, help="write every episode here")
    parser.add_argument("--pool", type=pathlib.Path, nargs="+", help="run nothing: pool these --json records' "
                        "failures, per moment")
    args = parser.parse_args()
    if args.pool:
        records = [read_record(path) for path in args.pool]
        failures = sum(1 for r in records for b in r["base"] if not b["success"])
        runs = sum(len(r["base"]) for r in records)
        lines = [f"switch test, pooled: {failures} failures in {runs} runs of {len(records)} records "
                 f"({', '.join(str(p) for p in args.pool)})", ""]
        for path, record in zip(args.pool, records, strict=True):
            lines += base_lines(path, record)
        lines += ["",
                 "| switch | failures | rescued, candidates | rescued, control | candidates - control (paired) |",
                 "|---|---|---|---|---|"]
        lines += [f"| {row['offset']} | {row['failures']} | {fmt(row['candidates'])} | {fmt(row['control'])} | "
                  f"{fmt(row['difference'], True)} |" for row in pooled(records)]
        if all(r["candidates"] == records[0]["candidates"] for r in records):
            per = pooled_per_candidate(records)
            moments = [row["offset"] for row in pooled(records)]
            lines += ["", "each candidate's rescued fraction minus the control's (the records share their candidates):",
                      "", "| candidate | " + " | ".join(moments) + " |", "|---|" + "---|" * len(moments)]
            lines += [f"| {label.split()[1]} | " + " | ".join(fmt(per[label][o], True) if o in per[label] else "–"
                                                             for o in moments) + " |"
                      for label in sorted(per, key=lambda s: int(s.split()[1]))]
        text = "\n".join(lines) + "\n"
        print(text)
        if args.out:
            args.out.write_text(text)
        return 0
    if args.setting is None:
        parser.error("--setting is required (or --pool)")
    if args.runs < 1 or args.envs < 1 or args.workers < 1:
        parser.error("--runs, --envs and --workers must be positive")
    if not 0 < args.epsilon < 0.1:
        parser.error(f"--epsilon must be in (0, 0.1) action units, got {args.epsilon}")
    try:
        offsets = [int(o) for o in args.offsets.split(",") if o]
    except ValueError:
        parser.error(f"--offsets must be whole seconds separated by commas, got {args.offsets!r}")
    if any(o < 1 for o in offsets):
        parser.error(f"--offsets must be at least 1 s, got {args.offsets!r}")
    try:
        setting = json.loads(args.setting.read_text())["params"]
        candidates = json.loads(args.candidates.read_text()) if args.candidates else []
        if not isinstance(candidates, list) or not all(isinstance(c, dict) for c in candidates):
            raise ValueError("candidates.json must be a list of settings (name -> value)")
    except (OSError, ValueError, KeyError, TypeError) as error:
        parser.error(f"reading --setting / --candidates: {error}")
    if not candidates and not args.extremes:
        parser.error("no candidates: give --candidates, --extremes or both")

    import gymnasium as gym

    import barn_gym  # (registers the face)
    from barn_gym.actions import parameter_values

    worlds = world_count(args.worlds, args.data_dir or None)
    kwargs: dict[str, Any] = {"world_set": args.worlds, "profile": args.profile, "planner": args.planner,
                              "controller": "fc10", "server_workers": args.workers}
    if args.data_dir:
        kwargs["data_dir"] = args.data_dir
    try:
        venv = gym.make_vec(TUNING_ID, num_envs=args.envs, **kwargs)
        config = {f["name"]: f["default"] for f in venv.unwrapped.server_spec["config"]}
        names, low, high = config["tuned_params"], config["param_low"], config["param_high"]
        constant = to_action(setting, names, low, high)
        others = [to_action(c, names, low, high) for c in candidates]
        if args.extremes:
            others += [tuple(end if i == k else a for i, a in enumerate(constant))
                       for k in range(len(constant)) for end in (-1.0, 1.0)]
    except (barn_gym.BarnGymError, ValueError) as error:
        raise SystemExit(f"switch_rescue: {error}") from None
    others = [a for a in others if max(abs(x - y) for x, y in zip(a, constant, strict=True)) > 1e-6]
    controls = args.controls or len(others)
    rng = np.random.default_rng(args.seed)
    nudges = [tuple(float(np.clip(c + args.epsilon * s, -1, 1)) for c, s in zip(constant, signs, strict=True))
              for signs in rng.choice([-1.0, 1.0], size=(controls, len(constant)))]
    runner = EpisodeRunner(venv)
    started = time.monotonic()

    base_jobs = [Job(w, args.seed * 10**6 + w * 1000 + r, constant, constant, 0, "constant")
                 for w in range(worlds) for r in range(args.runs)]
    base = runner.run(base_jobs, "constant")
    failures = [r for r in base if not r.outcome["success"]]
    labels = [f"candidate {k}" for k in range(len(others))] + [f"control {k}" for k in range(controls)]
    tries = list(others) + nudges
    offset_names = ["start"] + [f"{o} s" for o in offsets]
    jobs, keys = [], []
    for f, failure in enumerate(failures):
        begin = loop_start(failure)
        for name, o in zip(offset_names, [None] + offsets, strict=True):
            step = 0 if o is None else begin - o
            if step < 0 or (o is not None and step == 0):
                continue  # before the run's first step (or the same as a switch at the start)
            for label, after in zip(labels, tries, strict=True):
                jobs.append(Job(failure.job.world_index, failure.job.seed, constant, after, step, label))
                keys.append((f, name))
    replayed = runner.run(jobs, "replays")
    replays: dict[tuple[int, str], list[Result]] = {}
    for key, result in zip(keys, replayed, strict=True):
        replays.setdefault(key, []).append(result)
    venv.close()
    wall = time.monotonic() - started

    success = np.mean([r.outcome["success"] for r in base])
    loops = sum(1 for r in failures if ends_in_loop(r))
    starts = [loop_start(r) for r in failures]
    rows = summarize(failures, replays, offset_names)
    per = per_candidate(failures, replays, offset_names, labels[:len(others)])
    sources = ", ".join([str(args.candidates)] * bool(args.candidates) + ["the extremes"] * args.extremes)
    lines = [f"switch test: {args.planner} ({args.profile}), the constant of {args.setting} on {args.worlds} x "
             f"{args.runs} runs (seed {args.seed}); {len(others)} candidates ({sources}), "
             f"{controls} controls (the constant moved by {args.epsilon:g} in action units); {wall:.0f} s",
             "",
             f"the constant: success {success:.3f} ({len(base)} runs), {len(failures)} failures: "
             f"{sum(r.outcome['collision'] for r in failures)} collisions, {loops} ending in a span of infeasible "
             f"plans, {len(failures) - loops - sum(r.outcome['collision'] for r in failures)} other",
             f"the failures began (the step of the last span of infeasible plans, or of the collision): median "
             f"{np.median(starts) if starts else float('nan'):.0f} s, range {min(starts, default=0)}-"
             f"{max(starts, default=0)} s into the run",
             "",
             "| switch | failures | rescued, candidates | rescued, control | candidates - control (paired) | "
             "any candidate | any control |",
             "|---|---|---|---|---|---|---|"]
    for row in rows:
        lines.append(f"| {row['offset']} | {row['failures']} | {fmt(row['candidates'])} | {fmt(row['control'])} | "
                     f"{fmt(row['difference'], True)} | {fmt(row['candidates_any'])} | {fmt(row['control_any'])} |")
    lines += ["", "each candidate's rescued fraction minus the control's, paired over failures:", "",
              "| candidate | " + " | ".join(names) + " | " + " | ".join(offset_names) + " |",
              "|---|" + "---|" * (len(names) + len(offset_names))]
    for k, (label, action) in enumerate(zip(labels, others, strict=False)):
        values = parameter_values(action, low, high)
        lines.append(f"| {k} | " + " | ".join(f"{v:.3g}" for v in values) + " | "
                     + " | ".join(fmt(per[label][o], True) for o in offset_names) + " |")
    text = "\n".join(lines) + "\n"
    print(text)
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(text)
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        record = {"args": {k: str(v) for k, v in vars(args).items()}, "names": names, "constant": constant,
                  "candidates": others, "controls": nudges,
                  "base": [{"world_index": r.job.world_index, "seed": r.job.seed, **r.outcome,
                            "stuck_for": r.stuck_for} for r in base],
                  "replays": [{"failure": f, "offset": o, "label": r.job.label, "switch_step": r.job.switch_step,
                               **r.outcome} for (f, o), rs in replays.items() for r in rs],
                  "summary": rows}
        args.json.write_text(json.dumps(record))
    return 0


if __name__ == "__main__":
    sys.exit(main())
