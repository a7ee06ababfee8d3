"""A barn-server started by the client on a private endpoint, stopped at exit.

Where the executable comes from, first match wins:
  1. the `server_executable` argument (the envs' `server_executable=` kwarg),
  2. the BARN_SERVER environment variable,
  3. `barn_gym/bin/barn-server` inside the installed package (a wheel may carry it),
  4. the source checkout the package sits in: `$BARN_BUILD_DIR/bin`, then `<repo>/build/bin`,
  5. `barn-server` on PATH.

The endpoint is an ipc socket inside a fresh 0700 temporary directory, so no other user
and no other process of this machine finds it by scanning ports. The server is stopped
when the interpreter exits (atexit), and on Linux it is also told by the kernel to stop
when this process dies without running atexit (SIGKILL, a crash): PR_SET_PDEATHSIG.
Linux delivers that signal when the *thread* that started the server exits, so make the
first env of a process in a thread that lives as long as the envs (normally the main one).
A folder left behind by a process that could not clean up (SIGKILL) is removed by the next
client that starts a server, once the process that owned it is gone.

A forked child (multiprocessing, gymnasium's AsyncVectorEnv) shares its parent's server
while that lives: only the process that started a server stops it.
"""

from __future__ import annotations

import atexit
import ctypes
import glob
import os
import pathlib
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import warnings
from typing import Union

from barn_gym.errors import ServerNotFound, ServerStartFailed

_PACKAGE_DIR = pathlib.Path(__file__).resolve().parent
_PR_SET_PDEATHSIG = 1
_DIR_PREFIX = "barn-gym-"
_OWNER_FILE = "owner.pid"  # the client process that started the server of the folder

PathLike = Union[str, "os.PathLike[str]"]


def _process_running(pid: int) -> bool:
    """True while `pid` exists and is not a zombie (works for processes that are not ours)."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[-1].split()[0] != "Z"  # Z: a zombie
    except (FileNotFoundError, IndexError):
        return False
    except OSError:
        try:
            os.kill(pid, 0)
            return True
        except ProcessLookupError:
            return False
        except PermissionError:
            return True


def _sweep_stale_folders() -> None:
    """Removes the private folders of servers whose owning client died without cleaning up."""
    for folder in glob.glob(os.path.join(tempfile.gettempdir(), _DIR_PREFIX + "*")):
        try:
            if os.stat(folder).st_uid != os.getuid():
                continue
            owner = int(pathlib.Path(folder, _OWNER_FILE).read_text())
        except (OSError, ValueError):
            continue  # not ours, or still being set up
        if not _process_running(owner):
            shutil.rmtree(folder, ignore_errors=True)


def find_server_executable(explicit: PathLike | None = None) -> pathlib.Path:
    """The barn-server to start; ServerNotFound lists every place looked at."""
    looked: list[str] = []

    def usable(candidate: PathLike) -> bool:
        path = pathlib.Path(candidate)
        looked.append(str(path))
        return path.is_file() and os.access(path, os.X_OK)

    if explicit:
        if usable(explicit):
            return pathlib.Path(explicit)
        raise ServerNotFound(f"server_executable={explicit!r} is not an executable file")
    from_env = os.environ.get("BARN_SERVER")
    if from_env:
        if usable(from_env):
            return pathlib.Path(from_env)
        raise ServerNotFound(f"BARN_SERVER={from_env!r} is not an executable file")
    candidates = [_PACKAGE_DIR / "bin" / "barn-server"]
    if os.environ.get("BARN_BUILD_DIR"):
        candidates.append(pathlib.Path(os.environ["BARN_BUILD_DIR"]) / "bin" / "barn-server")
    candidates.append(_PACKAGE_DIR.parents[1] / "build" / "bin" / "barn-server")
    for candidate in candidates:
        if usable(candidate):
            return candidate
    on_path = shutil.which("barn-server")
    if on_path:
        return pathlib.Path(on_path)
    looked.append("barn-server on PATH")
    raise ServerNotFound(
        "cannot find barn-server; build it (`make build`), put it on PATH, set BARN_SERVER, "
        "or pass an address of a running server. Looked at: " + ", ".join(looked))


def _die_with_parent() -> None:
    """Runs in the child before exec: the kernel sends SIGTERM when the parent dies."""
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(_PR_SET_PDEATHSIG, signal.SIGTERM)
    except (OSError, AttributeError):
        pass  # not Linux: atexit still stops the server on a normal exit


class LocalServer:
    """One barn-server process with `workers` worker processes."""

    def __init__(self, workers: int | None = None, executable: PathLike | None = None,
                 log_level: str = "warn", start_timeout: float = 30.0) -> None:
        self.executable = find_server_executable(executable)
        self.workers = int(workers or os.cpu_count() or 1)
        self.owner_pid = os.getpid()
        _sweep_stale_folders()
        self._dir = tempfile.mkdtemp(prefix=_DIR_PREFIX)
        pathlib.Path(self._dir, _OWNER_FILE).write_text(str(self.owner_pid))
        self.endpoint = f"ipc://{self._dir}/server.sock"
        # The server is private to this user (an ipc socket in a 0700 folder), so it may read
        # any dataset folder the user can: data_dir= is not confined for it.
        command = [str(self.executable), "--bind", self.endpoint, "--workers", str(self.workers),
                   "--log-level", log_level, "--data-root", "/"]
        try:
            self.process = subprocess.Popen(
                command, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, text=True,
                preexec_fn=_die_with_parent if sys.platform.startswith("linux") else None)
        except OSError as error:
            shutil.rmtree(self._dir, ignore_errors=True)
            raise ServerStartFailed(f"cannot run {self.executable}: {error}") from error
        line = self._read_first_line(start_timeout)
        if not line.startswith("listening on "):
            self.stop()
            raise ServerStartFailed(
                f"{self.executable} did not start (exit status {self.process.poll()}); "
                f"it printed {line!r}")
        atexit.register(self.stop)

    def _read_first_line(self, timeout: float) -> str:
        result: list[str] = []
        stdout = self.process.stdout
        if stdout is None:
            return ""
        reader = threading.Thread(target=lambda: result.append(stdout.readline()), daemon=True)
        reader.start()
        reader.join(timeout)
        return result[0] if result else ""

    @property
    def pid(self) -> int:
        return self.process.pid

    @property
    def owned(self) -> bool:
        """Whether this process started the server (a forked child only borrows it)."""
        return os.getpid() == self.owner_pid

    def alive(self) -> bool:
        if not self.owned:  # not our child: poll() would misread ECHILD as an exit
            return _process_running(self.process.pid)
        return self.process.poll() is None

    def exit_description(self) -> str:
        if not self.owned:
            return "running" if self.alive() else "exited"
        code = self.process.poll()
        if code is None:
            return "running"
        if code < 0:
            return f"killed by signal {-code}"
        return f"exited with status {code}"

    def stop(self, timeout: float = 10.0) -> None:
        """SIGTERM, then SIGKILL after `timeout` s; idempotent. A no-op in a forked child."""
        if not self.owned:
            return
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGTERM)
            try:
                self.process.wait(timeout=timeout)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        if self.process.stdout:
            self.process.stdout.close()
        shutil.rmtree(self._dir, ignore_errors=True)
        atexit.unregister(self.stop)


_shared: LocalServer | None = None
_shared_lock = threading.Lock()


def shared_local_server(workers: int | None = None, executable: PathLike | None = None) -> LocalServer:
    """The process's auto-started server, (re)started on first use or after it died.

    Envs made without an address share it, so a trainer with several envs runs one
    supervisor with one set of workers.
    """
    global _shared
    with _shared_lock:
        if _shared is not None and not _shared.alive():
            _shared.stop()  # cleans up after it (only in the process that started it)
            _shared = None
        if _shared is None:
            _shared = LocalServer(workers=workers, executable=executable)
        elif (workers and int(workers) != _shared.workers) or (
                executable and pathlib.Path(executable).resolve() != _shared.executable.resolve()):
            warnings.warn(f"barn_gym: the local barn-server already runs ({_shared.executable}, "
                          f"{_shared.workers} workers); server_workers/server_executable apply "
                          "only to the first env of a process", stacklevel=4)
        return _shared
