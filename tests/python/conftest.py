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


@pytest.fixture(scope="session", autouse=True)
def sb3_log_folder(tmp_path_factory):
    """SB3 models the tests make with its default logger put an empty SB3-<date> folder in the
    temp dir at every learn(); $SB3_LOGDIR keeps them in the session's own temp folder."""
    previous = os.environ.get("SB3_LOGDIR")
    os.environ["SB3_LOGDIR"] = str(tmp_path_factory.mktemp("sb3"))
    yield
    if previous is None:
        os.environ.pop("SB3_LOGDIR", None)
    else:
        os.environ["SB3_LOGDIR"] = previous


def pytest_sessionfinish(session, exitstatus):
    """Tests kill servers on purpose (SIGKILL leaves no time to clean up): remove the private
    folders of those no longer running, as a starting barn-server would."""
    import shutil
    for folder in pathlib.Path("/tmp").glob("barn-server-*"):
        try:
            pid = int((folder / "supervisor.pid").read_text())
            os.kill(pid, 0)
        except ProcessLookupError:
            shutil.rmtree(folder, ignore_errors=True)
        except (OSError, ValueError):
            continue
