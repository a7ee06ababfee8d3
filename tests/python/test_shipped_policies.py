"""The trained hierarchy shipped in the results (the paper run's policies per seed) still
loads and drives barn-eval, as docs/training.md's example runs it: PT, RC and 2PT of every seed,
each policy on the face it was trained for."""

import json
import subprocess

import pytest
from barn_paths import REPO, build_dir

SHIPPED = REPO / "benchmarks" / "results" / "dev-2core-xeon" / "train_paper"
SEEDS = sorted(p for p in SHIPPED.glob("seed-*") if (p / "pt" / "policy.msgpack").exists())


def test_policies_are_shipped():
    assert SEEDS, f"no seed-*/pt/policy.msgpack under {SHIPPED}"
    for seed in SEEDS:
        for stage in ("pt", "rc", "pt2"):
            assert (seed / stage / "policy.msgpack").stat().st_size > 0, f"{seed.name}/{stage}"


@pytest.mark.parametrize("seed", SEEDS, ids=[s.name for s in SEEDS])
@pytest.mark.parametrize("tuner, controller", [("pt", "fc10"), ("pt", "rc50"), ("pt2", "rc50")])
def test_the_shipped_hierarchy_drives_barn_eval(seed, tuner, controller, tmp_path):
    out = tmp_path / "report.json"
    command = [str(build_dir() / "bin" / "barn-eval"), "--worlds", "gen:20000:1", "--controller", controller,
               "--tuning-policy", str(seed / tuner / "policy.msgpack"), "--out", str(out), "--quiet"]
    if controller == "rc50":
        command += ["--compensation-policy", str(seed / "rc" / "policy.msgpack")]
    result = subprocess.run(command, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    report = json.loads(out.read_text())
    assert report["summary"]["episodes"] == 1
    assert set(report["config"]["policies"]) == ({"tuning", "compensation"} if controller == "rc50" else {"tuning"})
