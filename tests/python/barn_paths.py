"""Where the tests find the repository and the built executables (a plain module, so that
test helpers can import it whichever conftest.py is loaded as `conftest`)."""

import os
import pathlib

REPO = pathlib.Path(__file__).resolve().parents[2]


def build_dir() -> pathlib.Path:
    return pathlib.Path(os.environ.get("BARN_BUILD_DIR", REPO / "build"))
