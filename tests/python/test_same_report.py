"""scripts/same_report.py: equal reports, differing results, and a field one report lacks
said once with what to do."""

import json
import pathlib
import subprocess
import sys

SCRIPT = pathlib.Path(__file__).resolve().parents[2] / "scripts" / "same_report.py"


def report(path, runs, wall=1.0):
    path.write_text(json.dumps({"worlds": [{"world": "barn:0", "runs": runs}], "summary": {"success": 1.0,
                                                                                         "wall_seconds": wall}}))
    return str(path)


def same_report(*args):
    result = subprocess.run([sys.executable, str(SCRIPT), *args], capture_output=True, text=True, timeout=60)
    return result.returncode, result.stdout


def test_the_wall_clock_aside_equal_reports_are_the_same(tmp_path):
    runs = [{"success": True, "time": 9.5}]
    code, out = same_report(report(tmp_path / "a.json", runs, 1.0), report(tmp_path / "b.json", runs, 7.0))
    assert code == 0 and "same results" in out


def test_a_different_result_is_listed(tmp_path):
    code, out = same_report(report(tmp_path / "a.json", [{"time": 9.5}]), report(tmp_path / "b.json", [{"time": 9.6}]))
    assert code == 1 and ".worlds[0].runs[0].time: 9.5 vs 9.6" in out


def test_diagnostics_in_one_report_only_are_named_once_with_the_fix(tmp_path):
    plain = [{"time": 9.5}, {"time": 8.0}]
    with_diagnostics = [{"time": 9.5, "diagnostics": {"cycles": 3}}, {"time": 8.0, "diagnostics": {"cycles": 4}}]
    first, second = report(tmp_path / "a.json", plain), report(tmp_path / "b.json", with_diagnostics)
    code, out = same_report(first, second)
    assert code == 1
    assert ("diagnostics: only in the second report (made with barn-eval --diagnostics), 2 places; "
            "--ignore diagnostics compares the rest") in out
    assert out.count("\n") == 2  # that one line and the count, nothing per run
    assert same_report(first, second, "--ignore", "diagnostics")[0] == 0
