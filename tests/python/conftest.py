"""Shared fixtures: where the built executables and the BARN dataset are."""

import os
import pathlib

import pytest
from barn_paths import REPO, build_dir


@pytest.fixture(scope="session")
def barn_worlds() -> pathlib.Path:
    exe = build_dir() / "bin" / "barn-worlds"
    if not exe.exists():
        pytest.fail(f"{exe} is missing: run `make build` first")
    return exe


@pytest.fixture(scope="session")
def barn_data_dir():
    """The real dataset: $BARN_DATA_DIR, else ../shared/barn; skips when neither exists."""
    candidates = [os.environ.get("BARN_DATA_DIR"), REPO.parent / "shared" / "barn"]
    for candidate in candidates:
        if candidate and (pathlib.Path(candidate) / "worlds").is_dir():
            return pathlib.Path(candidate)
    pytest.skip("BARN dataset not found (set BARN_DATA_DIR)")
