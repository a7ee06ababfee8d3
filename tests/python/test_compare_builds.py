"""benchmarks/compare_builds.py: two builds' closed-loop benchmarks in turn, tabulated."""

import os
import subprocess
import sys
import textwrap

from barn_paths import REPO

SCRIPT = REPO / "benchmarks" / "compare_builds.py"


def fake_bench(folder, name, rtf, cycle_us):
    """A stand-in for barn-bench: writes Google Benchmark JSON for the benchmarks its
    --benchmark_filter names (world w's factor is rtf * (w + 1); cycles cycle_us), and logs
    the filter it was given."""
    path = folder / name
    path.write_text(textwrap.dedent(f"""\
        #!{sys.executable}
        import json, sys
        args = dict(a.split("=", 1) for a in sys.argv[1:])
        wanted = args["--benchmark_filter"].split("|")
        with open({str(folder / (name + ".filters"))!r}, "a") as log:
            log.write(args["--benchmark_filter"] + "\\n")
        out = []
        for bench in wanted:
            for profile in (0, 1):
                if "Pipeline" in bench:
                    for w in (0, 5):
                        out.append({{"name": f"{{bench}}/{{w}}/{{profile}}",
                                    "realtime_factor": {rtf} * (w + 1) * (profile + 1)}})
                else:
                    out.append({{"name": f"{{bench}}/{{profile}}/iterations:1",
                                "median_us": {cycle_us} * (profile + 1),
                                "p99_us": 4 * {cycle_us}}})
        json.dump({{"benchmarks": out}}, open(args["--benchmark_out"], "w"))
        """))
    path.chmod(0o755)
    return path


def compare(*args):
    return subprocess.run([sys.executable, str(SCRIPT), *map(str, args)], capture_output=True,
                          text=True, env={**os.environ, "PYTHONDONTWRITEBYTECODE": "1"})


def test_medians_over_worlds_and_the_ratio_of_b_to_a(tmp_path):
    a = fake_bench(tmp_path, "a", rtf=100, cycle_us=200)
    b = fake_bench(tmp_path, "b", rtf=110, cycle_us=150)
    out = tmp_path / "table.md"
    result = compare(a, b, "--rounds", 2, "--planners", "teb", "--out", out)
    assert result.returncode == 0, result.stderr
    rows = [line for line in out.read_text().splitlines() if line.startswith("| ")]
    # Worlds 0 and 5 give 100 and 600 (gazebo): their median 350; ideal twice that.
    assert "| pipeline realtime factor per core (median over 10 worlds) | teb | gazebo | 350.0 | 385.0 | 1.10 |" in rows
    assert "| pipeline realtime factor per core (median over 10 worlds) | teb | ideal | 700.0 | 770.0 | 1.10 |" in rows
    assert "| planning cycle median (µs) | teb | gazebo | 200.0 | 150.0 | 0.75 |" in rows
    assert "| planning cycle p99 (µs) | teb | ideal | 800.0 | 600.0 | 0.75 |" in rows
    assert not any("| dwa |" in row for row in rows)
    # Each build ran once per round, asked for TEB's benchmarks only.
    for name in ("a", "b"):
        filters = (tmp_path / f"{name}.filters").read_text().split()
        assert filters == ["BM_PipelineFc10Episode|BM_TebPlanningCycle"] * 2


def test_bad_arguments_are_named(tmp_path):
    a = fake_bench(tmp_path, "a", rtf=1, cycle_us=1)
    result = compare(a, a, "--planners", "teb,ros")
    assert result.returncode != 0 and "--planners takes teb and/or dwa" in result.stderr
    result = compare(a, a, "--rounds", 0)
    assert result.returncode != 0 and "--rounds must be at least 1" in result.stderr
    result = compare(a, tmp_path / "missing")
    assert result.returncode != 0 and "no barn-bench at" in result.stderr
