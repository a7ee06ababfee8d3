"""scripts/report_table.py: a markdown row per report."""

import json
import subprocess
import sys

from barn_paths import REPO

SCRIPT = REPO / "scripts" / "report_table.py"


def table(*paths, prefix=None):
    args = [sys.executable, str(SCRIPT), *map(str, paths)]
    if prefix:
        args += ["--label-from", prefix]
    return subprocess.run(args, capture_output=True, text=True)


def write(path, **summary):
    path.write_text(json.dumps({"summary": summary}))
    return path


def test_rows_carry_the_summary_with_units(tmp_path):
    a = write(tmp_path / "abl_all_on.json", success=0.8125, collision=0.0, timeout=0.1875,
              time=19.54, score=0.2433, tracking_error=0.01912)
    b = write(tmp_path / "abl_none.json", success=0.0, collision=0.0, timeout=1.0, time=None,
              score=0.0, tracking_error=0.02)
    result = table(a, b, prefix="abl_")
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    assert lines[2] == "| all_on | 0.812 | 0.000 | 0.188 | 19.5 s | 0.243 | 0.0191 m |"
    assert lines[3].startswith("| none | 0.000 | 0.000 | 1.000 | – |")


def test_a_bad_report_gets_a_clear_error(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("{}")
    result = table(bad)
    assert result.returncode == 2 and "cannot read" in result.stderr and "bad.json" in result.stderr
    odd = write(tmp_path / "odd.json", success="yes")
    result = table(odd)
    assert result.returncode == 2 and "summary.success is not a number" in result.stderr


def run(success, loops=0, **ends):
    loop_ends = {"recovery": 0, "global_plan": 0, "robot_moved": 0, "other": 0, "run_end": 0, **ends}
    return {"success": success, "diagnostics": {"infeasible_loops": loops, "recoveries": ends.get("recovery", 0),
                                                "loop_ends": loop_ends}}


def test_diagnostics_count_the_failures_in_a_loop_and_what_ended_the_loops(tmp_path):
    report = tmp_path / "d.json"
    report.write_text(json.dumps({
        "summary": {"success": 0.5, "collision": 0.0, "timeout": 0.5, "time": 20.0, "score": 0.1,
                    "tracking_error": 0.02},
        "worlds": [{"world": "a", "runs": [run(True, 1, global_plan=1), run(False, 2, robot_moved=1, run_end=1)]},
                   {"world": "b", "runs": [run(False), run(True, 1, recovery=1)]}]}))
    result = table(report, "--diagnostics")
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    assert lines[0].endswith("| failures in a loop | loops (plan / recovery / else / end) | recoveries |")
    assert lines[2].endswith("| 1 of 2 | 4 (1 / 1 / 1 / 1) | 1 |")
    plain = write(tmp_path / "plain.json", success=1.0)
    plain.write_text(json.dumps({"summary": {"success": 1.0}, "worlds": [{"world": "a", "runs": [{"success": True}]}]}))
    result = table(plain, "--diagnostics")
    assert result.returncode == 2 and "without diagnostics" in result.stderr
