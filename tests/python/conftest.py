"""Shared fixtures: where the built executables and the BARN dataset are."""

import os
import pathlib

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


def build_dir() -> pathlib.Path:
    return pathlib.Path(os.environ.get("BARN_BUILD_DIR", REPO / "build"))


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
