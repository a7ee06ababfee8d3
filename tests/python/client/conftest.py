"""Fixtures of the client tests: the barn_gym package against the built barn-server.

Envs made without an address share one auto-started local server per test process
(barn_gym.local_server); tests that kill servers start their own."""

import os

import pytest
from barn_paths import build_dir
from barn_raw_client import policy_bytes

# The server under test is the one just built (make test-python sets BARN_BUILD_DIR).
os.environ.setdefault("BARN_SERVER", str(build_dir() / "bin" / "barn-server"))


@pytest.fixture
def compensation_policy_file(tmp_path):
    path = tmp_path / "compensation.policy"
    path.write_bytes(policy_bytes())
    return path
