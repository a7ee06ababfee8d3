"""barn_gym.local_server: finding barn-server, the auto-started server's lifetime (it never
outlives the process that started it) and what a dead one looks like to an env."""

import os
import pathlib
import signal
import subprocess
import sys
import textwrap
import time

import gymnasium as gym
import numpy as np
import pytest
from client_helpers import SMALL_WORLDS

import barn_gym
from barn_gym import local_server


def gone(pid, within=10.0):
    """True once `pid` has exited (or is a zombie nobody reaps yet), polling up to `within` s."""
    deadline = time.monotonic() + within
    while time.monotonic() < deadline:
        try:
            with open(f"/proc/{pid}/stat") as f:
                if f.read().split(") ")[-1].startswith("Z"):
                    return True
        except FileNotFoundError:
            return True
        time.sleep(0.05)
    return False


def test_where_the_server_comes_from(monkeypatch, tmp_path):
    with pytest.raises(barn_gym.ServerNotFound, match="nowhere/barn-server"):
        local_server.find_server_executable("/nowhere/barn-server")
    monkeypatch.setenv("BARN_SERVER", str(tmp_path / "absent"))
    with pytest.raises(barn_gym.ServerNotFound, match="BARN_SERVER"):
        local_server.find_server_executable()
    with pytest.raises(barn_gym.ServerNotFound, match="BARN_SERVER"):
        local_server.LocalServer()
    not_a_server = tmp_path / "fake-server"
    not_a_server.write_text("#!/bin/sh\necho hello\n")
    not_a_server.chmod(0o755)
    with pytest.raises(barn_gym.ServerStartFailed, match="did not start"):
        local_server.LocalServer(executable=not_a_server)


CHILD = textwrap.dedent("""
    import os, signal, sys
    import gymnasium as gym
    import barn_gym
    from barn_gym import local_server
    env = gym.make("barn_gym/Tuning-v0", world_set="gen:0:2")
    env.reset(seed=0)
    stats = env.unwrapped._group.parts[0].connection.call("stats")
    server = local_server._shared
    print(server.pid, *stats["worker_pids"], server._dir, flush=True)
    if sys.argv[1] == "kill":
        os.kill(os.getpid(), signal.SIGKILL)
""")


@pytest.mark.parametrize("how", ["exit", "kill"])
def test_no_auto_started_server_outlives_its_process(how):
    child = subprocess.run([sys.executable, "-c", CHILD, how], capture_output=True, text=True,
                           timeout=60, env=os.environ)
    fields = child.stdout.split()
    assert len(fields) >= 3, child.stderr
    *pids, private_dir = fields
    for pid in map(int, pids):
        assert gone(pid), f"process {pid} outlived the client ({how})"
    if how == "exit":
        assert not os.path.exists(private_dir), "the private endpoint's folder is removed"


def test_killing_the_auto_started_server_raises_then_the_env_recovers():
    env = gym.make("barn_gym/Tuning-v0", world_set=SMALL_WORLDS)
    env.reset(seed=0)
    server = env.unwrapped._group.parts[0].connection.server
    os.kill(server.pid, signal.SIGKILL)
    started = time.monotonic()
    with pytest.raises(barn_gym.ServerUnavailable, match="killed by signal 9"):
        env.step(np.zeros(4))
    assert time.monotonic() - started < 5, "a dead local server is noticed at once, not at the timeout"
    obs, info = env.reset(seed=0)  # a fresh server, the group made again
    assert env.unwrapped._group.parts[0].connection.server.pid != server.pid
    assert env.observation_space.contains(obs)
    env.step(np.zeros(4))
    env.close()


def _child_steps(queue):
    env = gym.make("barn_gym/Compensation-v0", world_set=SMALL_WORLDS)
    env.reset(seed=1)
    env.step(np.zeros(2))
    queue.put(env.unwrapped._group.parts[0].connection.server.pid)
    env.close()


def test_a_forked_child_borrows_the_parents_server_and_leaves_it_running():
    import multiprocessing
    env = gym.make("barn_gym/Tuning-v0", world_set=SMALL_WORLDS)
    env.reset(seed=0)
    server = env.unwrapped._group.parts[0].connection.server
    context = multiprocessing.get_context("fork")
    queue = context.Queue()
    child = context.Process(target=_child_steps, args=(queue,))
    child.start()
    child_server = queue.get(timeout=60)
    child.join(timeout=60)
    assert child.exitcode == 0
    assert child_server == server.pid, "the child used the parent's server"
    assert server.alive() and os.path.isdir(server._dir)
    env.step(np.zeros(4))
    other = gym.make("barn_gym/Compensation-v0", world_set=SMALL_WORLDS)
    other.reset(seed=0)
    other.close()
    env.close()


def test_folders_of_dead_clients_are_swept(tmp_path, monkeypatch):
    monkeypatch.setattr(local_server.tempfile, "tempdir", str(tmp_path))
    dead = subprocess.Popen(["true"])
    dead.wait()
    stale = tmp_path / "barn-gym-stale"
    stale.mkdir()
    (stale / "owner.pid").write_text(str(dead.pid))
    (stale / "server.sock").write_text("")
    alive = tmp_path / "barn-gym-alive"
    alive.mkdir()
    (alive / "owner.pid").write_text(str(os.getpid()))
    server = local_server.LocalServer(workers=1)
    try:
        assert not stale.exists() and alive.exists()
        assert pathlib.Path(server._dir).parent == tmp_path
    finally:
        server.stop()
    assert not pathlib.Path(server._dir).exists()
