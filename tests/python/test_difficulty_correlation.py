"""scripts/difficulty_correlation.py: Spearman of world index and time, failures at 100 s."""

import json
import subprocess
import sys

from barn_paths import REPO

SCRIPT = REPO / "scripts" / "difficulty_correlation.py"


def report(worlds):
    return {"worlds": [{"world": name, "runs": runs} for name, runs in worlds]}


def ok(time):
    return {"success": True, "time": time}


FAILED = {"success": False, "time": 7.0}  # a failed run's own time is not used


def correlation(tmp_path, content):
    path = tmp_path / "report.json"
    path.write_text(content if isinstance(content, str) else json.dumps(content))
    return subprocess.run([sys.executable, str(SCRIPT), str(path)], capture_output=True, text=True)


def test_harder_worlds_taking_longer_correlate_fully(tmp_path):
    result = correlation(tmp_path, report([("barn:0", [ok(10)]), ("barn:5", [ok(12), ok(14)]),
                                           ("barn:9", [FAILED])]))
    assert result.returncode == 0, result.stderr
    assert "= 1.000" in result.stdout and "worlds 3" in result.stdout


def test_a_failure_counts_as_the_timeout(tmp_path):
    # barn:0 fails (100 s), so the easiest world is the slowest: the order reverses.
    result = correlation(tmp_path, report([("barn:0", [FAILED]), ("barn:5", [ok(30)]),
                                           ("barn:9", [ok(20)]), ("gen:1:0", [ok(1)])]))
    assert result.returncode == 0, result.stderr
    assert "= -1.000" in result.stdout


def test_ties_share_their_rank(tmp_path):
    result = correlation(tmp_path, report([("barn:0", [ok(10)]), ("barn:1", [ok(10)]),
                                           ("barn:2", [ok(20)]), ("barn:3", [ok(15)])]))
    assert result.returncode == 0, result.stderr
    assert "= 0.738" in result.stdout  # ranks (1.5, 1.5, 4, 3) against (1, 2, 3, 4)


def test_bad_reports_get_a_clear_error(tmp_path):
    for content, needle in [("{", "cannot read"), ({"runs": []}, "cannot read"),
                            (report([("barn:0", [ok(1)])]), "at least 3"),
                            (report([(f"barn:{k}", [ok(5)]) for k in range(4)]), "constant")]:
        result = correlation(tmp_path, content)
        assert result.returncode == 2 and needle in result.stderr, (content, result.stderr)
