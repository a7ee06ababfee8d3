"""barn-worlds from the outside: its files read back with NumPy, its errors for bad input."""

import os
import subprocess

import numpy as np
import pytest


def run(exe, *args, env=None, check=True):
    full_env = dict(os.environ)
    full_env.pop("BARN_DATA_DIR", None)
    full_env.update(env or {})
    result = subprocess.run([str(exe), *map(str, args)], capture_output=True, text=True,
                            env=full_env, timeout=120)
    if check and result.returncode != 0:
        raise AssertionError(f"{args} failed ({result.returncode}): {result.stderr}")
    return result


def dilate(grid, radius=2):
    rows, cols = grid.shape
    out = np.zeros_like(grid)
    for r, c in zip(*np.nonzero(grid), strict=True):
        out[max(0, r - radius):r + radius + 1, max(0, c - radius):c + radius + 1] = 1
    return out


def test_generated_worlds_are_valid_barn_files(barn_worlds, tmp_path):
    run(barn_worlds, "generate", "--seed", 7, "--count", 4, "--out", tmp_path)
    for n in range(4):
        grid = np.load(tmp_path / "grid_files" / f"grid_{n}.npy")
        path = np.load(tmp_path / "path_files" / f"path_{n}.npy")
        assert grid.dtype == np.int64 and grid.shape == (30, 30)
        assert set(np.unique(grid)) <= {0, 1}
        assert grid[0].all() and grid[29].all(), "side rows are walls"
        assert path.dtype == np.int64 and path.ndim == 2 and path.shape[1] == 2
        assert (path[0] == path[1]).all(), "first point duplicated as in BARN"
        assert path[0, 1] == 0 and path[-1, 1] == 29
        assert np.abs(np.diff(path, axis=0)).max() <= 1, "8-connected steps"
        cspace = dilate(grid)
        assert not cspace[path[:, 0], path[:, 1]].any(), "path is free in the C-space"
        assert (tmp_path / f"world_{n}.world").read_text().count("unit_cylinder_") >= 96


def test_generation_is_deterministic_by_seed(barn_worlds, tmp_path):
    run(barn_worlds, "generate", "--seed", 3, "--count", 2, "--out", tmp_path / "a")
    run(barn_worlds, "generate", "--seed", 3, "--count", 2, "--out", tmp_path / "b")
    run(barn_worlds, "generate", "--seed", 4, "--count", 2, "--out", tmp_path / "c")
    a = (tmp_path / "a" / "world_1.world").read_bytes()
    assert a == (tmp_path / "b" / "world_1.world").read_bytes()
    assert a != (tmp_path / "c" / "world_1.world").read_bytes()


def test_generated_directory_reads_back_as_a_dataset(barn_worlds, tmp_path):
    run(barn_worlds, "generate", "--seed", 11, "--count", 2, "--out", tmp_path)
    listed = run(barn_worlds, "--worlds", "barn:0,1", "list", env={"BARN_DATA_DIR": str(tmp_path)})
    lines = listed.stdout.strip().splitlines()
    assert lines[1].split()[0] == "barn:0" and lines[2].split()[0] == "barn:1"
    shown = run(barn_worlds, "--data", tmp_path, "--worlds", "barn:1", "show", 0)
    assert "difficulty:" in shown.stdout


def test_show_draws_a_png(barn_worlds, tmp_path):
    picture = tmp_path / "w.png"
    shown = run(barn_worlds, "show", 0, "--png", picture)
    assert "world gen:0:0" in shown.stdout
    assert picture.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_show_on_the_real_dataset_matches_its_files(barn_worlds, barn_data_dir):
    shown = run(barn_worlds, "--data", barn_data_dir, "--worlds", "barn:all", "show", 0)
    assert "cylinders 209" in shown.stdout
    path = np.load(barn_data_dir / "paths" / "path_0.npy")
    assert f"reference path: {len(path)} cells" in shown.stdout
    metrics = np.load(barn_data_dir / "metrics" / "metrics_0.npy")
    assert f"closest_obstacle={metrics[0]:.5f}" in shown.stdout


@pytest.mark.parametrize("args, needle", [
    (["frobnicate"], "not expected: frobnicate"),
    (["show"], "N is required"),
    (["show", "x"], "N: must be an integer"),
    (["show", "50"], "world number must be an integer in [0, 49]"),
    (["--worlds", "barn:all", "list"], "BARN_DATA_DIR"),
    (["--worlds", "gen:1", "list"], "gen:SEED:COUNT"),
    (["--worlds", "nowhere", "list"], "unknown set"),
    (["--worlds", "barn:vall", "check"], "a BARN world index (or all, test, train, val, fit)"),
    (["--worlds", "barn:val", "check"], "BARN_DATA_DIR"),
    (["generate", "--seed", "1"], "--count is required"),
    (["generate", "--seed", "-3", "--count", "1", "--out", "/tmp/x"], "--seed"),
    (["--bogus"], "not expected: --bogus"),
    (["--worlds"], "--worlds: 1 required"),
    ([], "no command given"),
])
def test_bad_arguments_get_a_clear_error(barn_worlds, args, needle):
    result = run(barn_worlds, *args, check=False)
    assert result.returncode == 2, result.stderr
    assert needle in result.stderr


def test_check_validates_a_set_without_loading_its_worlds(barn_worlds):
    # gen:0:100000 would take minutes to generate; checking it does not generate any.
    result = run(barn_worlds, "--worlds", "gen:0:100000", "check")
    assert result.stdout.strip() == "gen:0:100000: 100000 worlds (gen:0:0 .. gen:0:99999)"


def test_a_dataset_directory_that_is_not_one_is_named(barn_worlds, tmp_path):
    result = run(barn_worlds, "--data", tmp_path, "--worlds", "barn:all", "list", check=False)
    assert result.returncode == 1
    assert str(tmp_path) in result.stderr
