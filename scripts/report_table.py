#!/usr/bin/env python3
"""One markdown table row per barn-eval report: its summary beside its label.

  scripts/report_table.py [--label-from NAME_PREFIX] [--diagnostics] REPORT.json [REPORT.json ...]

Each row is `| label | success | collision | timeout | time | score | tracking error |`, the
label being the file name without `.json` (and without NAME_PREFIX when given). With
--diagnostics (reports of `barn-eval --diagnostics`) three columns follow, summed over the
runs: the failed runs that ended in a stuck loop ("N of M"), the loops with what ended them
(a new global plan / a recovery / something else: the robot moved or otherwise / the run's
end) and move_base's recoveries."""
import argparse
import json
import math
import pathlib
import sys

COLUMNS = ("success", "collision", "timeout", "time", "score", "tracking_error")


def cell(key: str, value: object) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "–"
    if not isinstance(value, (int, float)):
        raise ValueError(f"summary.{key} is not a number: {value!r}")
    if key == "time":
        return f"{value:.1f} s"
    if key == "tracking_error":
        return f"{value:.4f} m"
    return f"{value:.3f}"


def diagnostics_cells(report: dict) -> list[str]:
    """The stuck-loop columns, from every run's diagnostics."""
    failures = failures_in_loop = loops = recoveries = 0
    ends = {"global_plan": 0, "recovery": 0, "else": 0, "run_end": 0}
    for world in report["worlds"]:
        for run in world["runs"]:
            d = run.get("diagnostics")
            if d is None:
                raise ValueError(f"world {world.get('world')}: a run without diagnostics "
                                 "(run barn-eval with --diagnostics)")
            loop_ends = d["loop_ends"]
            if not run["success"]:
                failures += 1
                failures_in_loop += loop_ends["run_end"] > 0
            loops += d["infeasible_loops"]
            recoveries += d["recoveries"]
            ends["global_plan"] += loop_ends["global_plan"]
            ends["recovery"] += loop_ends["recovery"]
            ends["else"] += loop_ends["robot_moved"] + loop_ends["other"]
            ends["run_end"] += loop_ends["run_end"]
    by_end = " / ".join(str(v) for v in ends.values())
    return [f"{failures_in_loop} of {failures}", f"{loops} ({by_end})" if loops else "0", str(recoveries)]


def row(path: pathlib.Path, prefix: str, diagnostics: bool = False) -> str:
    report = json.loads(path.read_text())
    summary = report["summary"]
    label = path.stem.removeprefix(prefix) if prefix else path.stem
    cells = [label] + [cell(k, summary.get(k)) for k in COLUMNS]
    if diagnostics:
        cells += diagnostics_cells(report)
    return "| " + " | ".join(cells) + " |"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("reports", nargs="+", type=pathlib.Path)
    parser.add_argument("--label-from", default="", help="a prefix to strip from the labels")
    parser.add_argument("--diagnostics", action="store_true",
                        help="add the stuck-loop columns (reports of barn-eval --diagnostics)")
    args = parser.parse_args()
    rows = []
    for path in args.reports:
        try:
            rows.append(row(path, args.label_from, args.diagnostics))
        except (OSError, json.JSONDecodeError, KeyError, TypeError, ValueError) as error:
            print(f"report_table: cannot read {path}: {error}", file=sys.stderr)
            return 2
    header = ["report", "success", "collision", "timeout", "time", "score", "tracking error"]
    if args.diagnostics:
        header += ["failures in a loop", "loops (plan / recovery / else / end)", "recoveries"]
    print("| " + " | ".join(header) + " |")
    print("|" + "---|" * len(header))
    print("\n".join(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
