#!/usr/bin/env python3
"""Runs every committed barn-eval report again from the configuration it records and says,
per file, whether the new run gives the same results (scripts/same_report.py --results).
Used to show that a change left behaviour untouched.

  scripts/rerun_reports.py [FOLDER] [--barn-eval PATH] [--out DIR] [--jobs N] [--only NAME]
                           [--replace]

FOLDER: where the reports are (default benchmarks/results/dev-2core-xeon; every *.json below
it with worlds, summary and config). Each report's command is rebuilt from its config: world
set, profile, planner, TEB configuration, controller, runs, seed, laser noise, latency,
drive, every parameter as --param, and --diagnostics when its runs carry diagnostics. A field
that the committed report lacks and the new one has (tracking_error_true, added after some
reports were made) is named, not counted as a difference. A report that differs is said with
its summary before and after. With --replace every rerun report is written over the committed
one, and its barn-eval console over the committed console beside it (the .txt of the same
name) when there is one: how the committed reports follow a change of behaviour. Exit status
0 when every report is the same (or, with --replace, when every rerun succeeded), 1 otherwise."""
import argparse
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from same_report import differences  # noqa: E402


def command_of(report: dict, barn_eval: str, out: str, jobs: int) -> list[str]:
    config = report["config"]
    if config.get("policies"):
        raise ValueError("runs with frozen policies are not rerun here (their files are not recorded)")
    command = [barn_eval, "--quiet", "--out", out, "--jobs", str(jobs),
               "--worlds", config["worlds"], "--profile", config["profile"],
               "--planner", config["planner"], "--controller", config["controller"],
               "--runs", str(config["runs"]), "--seed", str(config["seed"]),
               "--drive", config["drive"]]
    if "teb" in config and config["planner"] == "teb":
        command += ["--teb", config["teb"]]
    if not config["laser_noise"]:
        command.append("--no-noise")
    if config["planner_latency"]:
        command += ["--latency", repr(config["planner_latency"])]
    for name, value in config.get("params", {}).items():
        command += ["--param", f"{name}={value!r}"]
    first_run = report["worlds"][0]["runs"][0] if report["worlds"] else {}
    if "diagnostics" in first_run:
        command.append("--diagnostics")
    return command


SUMMARY_FIELDS = ("success", "collision", "timeout", "time", "score")


def summary_change(old: dict, new: dict) -> str:
    """The summary's headline figures before -> after."""
    def text(value):
        return "n/a" if value is None else f"{value:.3f}"
    return ", ".join(f"{field} {text(old['summary'].get(field))} -> {text(new['summary'].get(field))}"
                     for field in SUMMARY_FIELDS)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folder", nargs="?", default="benchmarks/results/dev-2core-xeon")
    parser.add_argument("--barn-eval", default="build/bin/barn-eval")
    parser.add_argument("--out", default=None, help="where the new reports go (default: a temporary folder)")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--only", action="append", default=[], metavar="NAME",
                        help="rerun only reports whose path contains NAME (repeatable)")
    parser.add_argument("--replace", action="store_true",
                        help="write each rerun report (and its console) over the committed one")
    args = parser.parse_args()
    folder = pathlib.Path(args.folder)
    if not folder.is_dir():
        parser.error(f"{folder} is not a folder")
    if not os.access(args.barn_eval, os.X_OK):
        parser.error(f"--barn-eval {args.barn_eval} is not an executable (build it first)")
    out = pathlib.Path(args.out or tempfile.mkdtemp(prefix="rerun_reports_"))
    out.mkdir(parents=True, exist_ok=True)
    reports = []
    for path in sorted(folder.rglob("*.json")):
        try:
            report = json.loads(path.read_text())
        except json.JSONDecodeError:
            continue
        is_report = isinstance(report, dict) and {"worlds", "summary", "config"} <= set(report)
        if is_report and (not args.only or any(name in str(path) for name in args.only)):
            reports.append((path, report))
    if not reports:
        parser.error(f"no barn-eval report under {folder}")
    failed = 0
    for path, report in reports:
        name = path.relative_to(folder)
        new_path = out / str(name).replace("/", "__")
        try:
            command = command_of(report, args.barn_eval, str(new_path), args.jobs)
        except ValueError as error:
            print(f"{name}: not rerun: {error}")
            failed += 1
            continue
        run = subprocess.run(command, capture_output=True, text=True)
        if run.returncode != 0:
            print(f"{name}: barn-eval failed ({run.returncode}): {run.stderr.strip()[-500:]}")
            failed += 1
            continue
        new = json.loads(new_path.read_text())
        new_results = {k: new.get(k) for k in ("worlds", "summary")}
        old_results = {k: report.get(k) for k in ("worlds", "summary")}
        # A field only the new report has (one the committed report predates) is said, not
        # counted; wherever both have a field it is compared.
        found, ignored = [], set()
        for line in differences(new_results, old_results):
            where, _, which = line.rpartition(": only in ")
            if where and which == "the first":
                ignored.add(where.rsplit(".", 1)[-1])
            else:
                found.append(line)
        note = f" (ignoring {', '.join(sorted(ignored))}: not in the committed report)" if ignored else ""
        if found:
            if not args.replace:
                failed += 1
            print(f"{name}: DIFFERENT{note}, {len(found)} differences: {summary_change(report, new)}")
        else:
            episodes = new["summary"].get("episodes")
            print(f"{name}: same results{note} ({episodes} episodes)")
        if args.replace:
            shutil.copyfile(new_path, path)
            console = path.with_suffix(".txt")
            if console.exists():
                console.write_text(run.stdout.replace(str(new_path), path.name))
    print(f"{len(reports) - failed} of {len(reports)} reports "
          f"{'rerun' if args.replace else 'the same'}; new reports in {out}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
