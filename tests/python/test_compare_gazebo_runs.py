"""scripts/compare_gazebo_runs.py: a report beside Gazebo per-run results, world by world."""

import json
import subprocess
import sys

from barn_paths import REPO

SCRIPT = REPO / "scripts" / "compare_gazebo_runs.py"


def run(tmp_path, report, gazebo_lines):
    report_path, gazebo_path = tmp_path / "report.json", tmp_path / "out.txt"
    report_path.write_text(json.dumps(report))
    gazebo_path.write_text(gazebo_lines)
    return subprocess.run([sys.executable, str(SCRIPT), str(report_path), str(gazebo_path)],
                          capture_output=True, text=True)


def ours(success_by_world):
    return {"worlds": [{"world": f"barn:{w}",
                        "runs": [{"success": s, "collision": not s, "timeout": False,
                                  "time": 20.0 + w} for s in runs]}
                       for w, runs in success_by_world.items()]}


GAZEBO = "".join(f"{w} {s} {1 - s} 0 {20.0 + w:.4f} 1.0\n"
                 for w, runs in {0: [1, 1], 6: [1, 0], 12: [0, 0]}.items() for s in runs)


def test_agreeing_worlds_correlate_fully(tmp_path):
    result = run(tmp_path, ours({0: [True, True], 6: [True, False], 12: [False, False], 99: [True]}),
                 GAZEBO)
    assert result.returncode == 0, result.stderr
    assert "worlds in common: 3" in result.stdout
    assert "per-world success rate: pearson 1.000, spearman 1.000" in result.stdout
    # Both summaries: success (1 + 0.5 + 0) / 3, collision the rest.
    assert result.stdout.count("0.500") >= 4


def test_a_disagreeing_world_is_listed(tmp_path):
    result = run(tmp_path, ours({0: [False, False], 6: [True, False], 12: [True, True]}), GAZEBO)
    assert result.returncode == 0, result.stderr
    assert "barn:0: success ours 0.0, gazebo 1.0" in result.stdout
    assert "pearson -1.000" in result.stdout


def test_bad_input_is_named(tmp_path):
    result = run(tmp_path, ours({0: [True]}), "0 1 0 0\n")
    assert result.returncode == 2 and "line 1: expected 6 fields" in result.stderr
    result = run(tmp_path, ours({0: [True]}), GAZEBO)
    assert result.returncode == 2 and "1 worlds in common" in result.stderr
