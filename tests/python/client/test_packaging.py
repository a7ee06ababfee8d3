"""The client's wheel: every package and the shipped configs inside, built without warnings
about data that would be left out."""

import pathlib
import shutil
import subprocess
import sys
import zipfile

CLIENT = pathlib.Path(__file__).resolve().parents[3] / "client_py"


def test_the_wheel_holds_the_configs_and_builds_without_package_warnings(tmp_path):
    source = tmp_path / "client_py"
    shutil.copytree(CLIENT, source, ignore=shutil.ignore_patterns("build", "*.egg-info", ".mypy_cache",
                                                                  "__pycache__", "bin"))
    built = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-v",
                            str(source), "-w", str(tmp_path / "wheel")], capture_output=True, text=True, timeout=300)
    assert built.returncode == 0, built.stdout[-2000:] + built.stderr[-2000:]
    log = built.stdout + built.stderr
    assert "would be ignored" not in log and "is importable" not in log
    (wheel,) = (tmp_path / "wheel").glob("barn_gym-*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    for name in ("barn_gym/configs/paper.toml", "barn_gym/configs/demo.toml", "barn_gym/py.typed",
                 "barn_gym/pipeline/cli.py", "barn_gym/env.py"):
        assert name in names, f"{name} is not in the wheel"
