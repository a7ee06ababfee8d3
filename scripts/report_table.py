#!/usr/bin/env python3
"""One markdown table row per barn-eval report: its summary beside its label.

  scripts/report_table.py [--label-from NAME_PREFIX] REPORT.json [REPORT.json ...]

Each row is `| label | success | collision | timeout | time | score | tracking error |`, the
label being the file name without `.json` (and without NAME_PREFIX when given)."""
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


def row(path: pathlib.Path, prefix: str) -> str:
    summary = json.loads(path.read_text())["summary"]
    label = path.stem.removeprefix(prefix) if prefix else path.stem
    return "| " + " | ".join([label] + [cell(k, summary.get(k)) for k in COLUMNS]) + " |"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("reports", nargs="+", type=pathlib.Path)
    parser.add_argument("--label-from", default="", help="a prefix to strip from the labels")
    args = parser.parse_args()
    rows = []
    for path in args.reports:
        try:
            rows.append(row(path, args.label_from))
        except (OSError, json.JSONDecodeError, KeyError, TypeError, ValueError) as error:
            print(f"report_table: cannot read {path}: {error}", file=sys.stderr)
            return 2
    print("| report | success | collision | timeout | time | score | tracking error |")
    print("|---|---|---|---|---|---|---|")
    print("\n".join(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
