"""A server that one careless or hostile client cannot take down: each test below is one
finding of the hardening issue, tried against a real barn-server as an attacker would, and
each fails on the server before it (amplified replies, no caps, slow readers, guessable
groups, fd exhaustion, head-of-line blocking, half-applied requests, validation gaps,
unnamed shutdown errors, invalid UTF-8, stale folders)."""

import contextlib
import os
import pathlib
import resource
import signal
import tempfile
import time

import msgpack
import numpy as np
import pytest
import zmq
from barn_raw_client import Client, Server, array, unarray

ZERO4 = array(np.zeros((1, 4), np.float32))


def rss_mib(pid):
    for line in pathlib.Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    return 0.0


def ping_seconds(client):
    start = time.monotonic()
    client.ok(op="ping")
    return time.monotonic() - start


@pytest.fixture
def server():
    with Server(workers=2) as s:
        yield s


@pytest.fixture
def client(server):
    c = Client(server.endpoint)
    yield c
    c.close()


def one_env_group(client, face="tuning", count=1):
    group = client.ok(op="make", face=face, count=count, config={"world_set": "gen:0:4"})["group"]
    client.ok(op="reset", group=group, seed=1)
    return group


# 1. Memory amplification: a 3 KB render request made a 1.4 GB reply.
def test_render_names_distinct_envs_and_its_reply_size_is_checked_before_work():
    with Server(workers=1, extra=["--max-reply-bytes", str(2 << 20)]) as server:
        client = Client(server.endpoint)
        group = one_env_group(client)
        start = time.monotonic()
        repeated = client.call(op="render", group=group, envs=[0] * 3000)
        assert repeated["error"]["code"] == "bad_request"
        assert "named twice" in repeated["error"]["message"]
        big = one_env_group(client, count=8)  # 8 frames of 468,000 bytes > 2 MiB
        too_large = client.call(op="render", group=big)
        assert too_large["error"]["code"] == "too_large"
        assert "--max-reply-bytes" in too_large["error"]["message"]
        assert time.monotonic() - start < 10
        frames = unarray(client.ok(op="render", group=big, envs=[0, 1, 2, 3])["frames"])
        assert frames.shape[0] == 4
        # Each group is bounded by its own worlds' frame: the dynamic arena's is 620,400 bytes.
        arena = client.ok(op="make", face="tuning", count=4,
                          config={"world_set": "dyna:easy:0:4"})["group"]
        client.ok(op="reset", group=arena, seed=1)
        assert client.call(op="render", group=arena)["error"]["code"] == "too_large"
        assert unarray(client.ok(op="render", group=arena, envs=[0, 1, 2])["frames"]).shape == (
            3, 440, 470, 3)
        # A group whose step reply alone would pass the cap is refused at make.
        huge = client.call(op="make", face="compensation", count=1000,
                           config={"world_set": "gen:0:4"})
        assert huge["error"]["code"] == "too_large" and "fewer envs" in huge["error"]["message"]
        client.close()


# 1b. Found by the fuzzer: msgpack-c allocates a container's elements at its header, so 7
#     bytes claiming 0xdddddddd elements made the server allocate about 90 GB.
def test_a_few_bytes_claiming_billions_of_elements_are_refused(server, client):
    reply = client.raw(b"\x91\xdd\xdd\xdd\xdd\xdd\x01")
    assert reply["error"]["code"] == "bad_message"
    assert "claims more elements" in reply["error"]["message"]
    assert rss_mib(server.process.pid) < 200
    client.ok(op="ping")


# 2. No caps on groups or envs: 2,000 one-env groups took 1.3 GB per worker.
def test_groups_and_envs_are_capped_per_connection_and_in_total():
    extra = ["--max-groups-per-connection", "3", "--max-envs-per-connection", "6",
             "--max-groups", "5", "--max-envs", "8", "--max-envs-per-group", "4"]
    with Server(workers=1, extra=extra) as server:
        a, b = Client(server.endpoint), Client(server.endpoint)
        config = {"world_set": "gen:0:2"}
        too_big = a.call(op="make", face="compensation", count=5, config=config)
        assert too_big["error"]["code"] == "limit_exceeded"
        assert "--max-envs-per-group" in too_big["error"]["message"]
        groups = [a.ok(op="make", face="compensation", count=1, config=config)["group"]
                  for _ in range(3)]
        fourth = a.call(op="make", face="compensation", count=1, config=config)
        assert fourth["error"]["code"] == "limit_exceeded"
        assert "--max-groups-per-connection" in fourth["error"]["message"]
        # Another connection has its own allowance, up to the server's total.
        b.ok(op="make", face="compensation", count=4, config=config)
        total = b.call(op="make", face="compensation", count=2, config=config)
        assert total["error"]["code"] == "limit_exceeded"
        assert "--max-envs" in total["error"]["message"]
        # Closing frees the allowance.
        a.ok(op="close", group=groups[0])
        a.ok(op="make", face="compensation", count=1, config=config)
        limits = a.ok(op="hello")["limits"]
        assert limits["max_groups"] == 5 and limits["max_envs"] == 8
        a.close()
        b.close()


# 3. Slow readers: 24 unread render replies left 1 GB queued in the supervisor.
def test_a_peer_that_does_not_read_is_refused_once_its_unread_replies_pass_the_limit():
    with Server(workers=1, extra=["--max-queued-bytes-per-peer", str(2 << 20)]) as server:
        setup = Client(server.endpoint)
        group = one_env_group(setup, count=4)
        slow = zmq.Context.instance().socket(zmq.DEALER)
        slow.setsockopt(zmq.RCVHWM, 1)      # its ZeroMQ queue takes one message,
        slow.setsockopt(zmq.RCVBUF, 65536)  # its kernel buffer little more
        slow.setsockopt(zmq.LINGER, 0)
        slow.connect(server.endpoint)
        request = msgpack.packb({"op": "render", "group": group}, use_bin_type=True)
        for _ in range(60):  # 60 replies of 1.9 MB asked for, none read
            slow.send(request)
        time.sleep(3)
        assert rss_mib(server.process.pid) < 200, "the supervisor parked the replies"
        stats = setup.ok(op="stats")
        assert stats["queued_reply_bytes"] < 16 << 20
        codes = []
        slow.setsockopt(zmq.RCVTIMEO, 20000)
        for _ in range(60):
            reply = msgpack.unpackb(slow.recv(), raw=False)
            codes.append("frames" if reply["ok"] else reply["error"]["code"])
        assert "frames" in codes and "limit_exceeded" in codes
        slow.close()
        setup.close()


# 4. No ownership: group ids were 1, 2, 3, ... and anyone could step or close any.
def test_groups_belong_to_the_connection_that_made_them(server):
    owner, other = Client(server.endpoint), Client(server.endpoint)
    handles = [owner.ok(op="make", face="tuning", count=1, config={"world_set": "gen:0:2"})["group"]
               for _ in range(3)]
    assert min(handles) > 1 << 20 and len(set(handles)) == 3
    assert max(handles) - min(handles) > 100, "handles are not consecutive"
    group = handles[0]
    owner.ok(op="reset", group=group, seed=0)
    for request in ({"op": "step", "group": group, "action": ZERO4},
                    {"op": "close", "group": group}, {"op": "render", "group": group},
                    {"op": "reset", "group": group}):
        # A neighbouring handle, as a guessing client would try, is not a group either.
        for target in (group, group + 1):
            reply = other.call(**{**request, "group": target}) if target != group else None
            if reply is not None:
                assert reply["error"]["code"] == "unknown_group"
    owner.ok(op="step", group=group, action=ZERO4)
    owner.close()
    other.close()


# 5. File descriptors: many connections, then a worker restart, aborted the server.
def test_a_connection_flood_is_refused_and_a_worker_can_still_be_replaced():
    def low_fd_limit():
        resource.setrlimit(resource.RLIMIT_NOFILE, (200, 200))
    with Server(workers=2, preexec_fn=low_fd_limit) as server:
        main = Client(server.endpoint)
        limits = main.ok(op="hello")["limits"]
        assert limits["max_connections"] == 200 - 64 - 16  # room kept for the workers
        pids = main.ok(op="stats")["worker_pids"]
        # The flood's own context, destroyed however the test ends: a context left to the
        # garbage collector with open sockets blocks the interpreter's exit in term().
        context = zmq.Context()
        try:
            flood = []
            for _ in range(400):
                s = context.socket(zmq.DEALER)
                s.setsockopt(zmq.LINGER, 0)
                s.connect(server.endpoint)
                with contextlib.suppress(zmq.Again):
                    s.send(msgpack.packb({"op": "ping"}), zmq.NOBLOCK)
                flood.append(s)
            time.sleep(1.0)
            os.kill(pids[0], signal.SIGKILL)
            deadline = time.monotonic() + 20
            replaced = False
            while time.monotonic() < deadline and not replaced:
                time.sleep(0.5)
                replaced = main.ok(op="stats")["worker_pids"][0] not in (pids[0], -1)
            assert server.process.poll() is None, "the server died"
            assert replaced, "the killed worker was not replaced under the flood"
            answered = sum(1 for s in flood if s.poll(10))
            assert 0 < answered <= limits["max_connections"]
        finally:
            context.destroy(linger=0)
        time.sleep(0.5)
        fresh = Client(server.endpoint)
        group = one_env_group(fresh, count=2)
        fresh.ok(op="step", group=group, action=array(np.zeros((2, 4), np.float32)))
        assert fresh.ok(op="stats")["connections"] <= 3
        fresh.close()
        main.close()


# 6. Head-of-line blocking: a ping waited 15 s behind another client's big step, and a
#    stopped worker blocked every client for the worker timeout (120 s).
def test_other_clients_are_answered_while_a_worker_computes():
    with Server(workers=1) as server:
        busy, other = Client(server.endpoint), Client(server.endpoint)
        group = busy.ok(op="make", face="tuning", count=256, config={"world_set": "gen:0:8"})["group"]
        busy.ok(op="reset", group=group, seed=0)
        busy.socket.send(msgpack.packb(
            {"op": "step", "group": group, "action": array(np.zeros((256, 4), np.float32))},
            use_bin_type=True))
        # Answered while the step computes: the proof is the order of the replies (a timed
        # bound would be noise on a shared machine; the old server took the step's time).
        assert ping_seconds(other) < 5
        other.ok(op="spec", face="compensation")
        assert busy.socket.poll(0) == 0, "the step had finished: the test proved nothing"
        assert msgpack.unpackb(busy.socket.recv(), raw=False)["ok"]
        busy.close()
        other.close()


def test_a_stopped_worker_is_detected_by_its_heartbeat_and_replaced():
    with Server(workers=2, extra=["--heartbeat-timeout", "1.5"]) as server:
        client, other = Client(server.endpoint), Client(server.endpoint)
        group = one_env_group(client)  # on worker 0, the least loaded
        pids = client.ok(op="stats")["worker_pids"]
        os.kill(pids[0], signal.SIGSTOP)
        try:
            start = time.monotonic()
            client.socket.send(msgpack.packb({"op": "step", "group": group, "action": ZERO4},
                                             use_bin_type=True))
            other.ok(op="ping")  # answered while the step waits on the stopped worker
            assert client.socket.poll(0) == 0, "the supervisor waited on the stopped worker"
            reply = msgpack.unpackb(client.socket.recv(), raw=False)
            assert reply["error"]["code"] == "worker_lost"
            assert "heartbeat" in reply["error"]["message"]
            assert time.monotonic() - start < 20  # 1.5 s of heartbeat timeout, not 120 s
        finally:
            with contextlib.suppress(ProcessLookupError):
                os.kill(pids[0], signal.SIGCONT)
        fresh = one_env_group(client)
        client.ok(op="step", group=fresh, action=ZERO4)
        client.close()
        other.close()


# 7. Failed requests changed state: a reset with one bad world_index reset the others.
def test_a_failed_reset_or_step_changes_no_env_and_names_the_group_index(server, client):
    group = client.ok(op="make", face="tuning", count=4, config={"world_set": "gen:0:10"})["group"]
    client.ok(op="reset", group=group, seed=5)
    before = unarray(client.ok(op="step", group=group,
                               action=array(np.zeros((4, 4), np.float32)))["obs"]["obs:scan"])
    bad = client.call(op="reset", group=group,
                      options=[{"world_index": 1}, None, None, {"world_index": 99}])
    assert bad["error"]["code"] == "bad_request" and "options[3]" in bad["error"]["message"]
    # Nothing was reset: a masked reset of no env returns everyone's current observation.
    now = client.ok(op="reset", group=group, mask=array(np.zeros(4, bool)))
    assert (unarray(now["obs"]["obs:scan"]) == before).all()
    unknown = client.call(op="reset", group=group, options=[{"world": 1}, None, None, None])
    assert unknown["error"]["code"] == "bad_request" and "world" in unknown["error"]["message"]
    fresh = client.ok(op="make", face="tuning", count=4, config={"world_set": "gen:0:10"})["group"]
    client.ok(op="reset", group=fresh, mask=array(np.array([True, True, True, False])))
    never = client.call(op="step", group=fresh, action=array(np.zeros((4, 4), np.float32)))
    assert never["error"]["code"] == "bad_request" and "env 3 was never reset" in never["error"]["message"]


# 8. Validation gaps: a malformed world file reported "internal", only at reset; data_dir
#    took any server path, and its errors told "missing" from "no world file".
@pytest.fixture
def dataset_with_a_broken_world(barn_data_dir):
    with tempfile.TemporaryDirectory() as root:
        data = pathlib.Path(root, "barn")
        (data / "worlds").mkdir(parents=True)
        for name in ("paths", "grids"):
            (data / name).symlink_to(pathlib.Path(barn_data_dir, name))
        for world in pathlib.Path(barn_data_dir, "worlds").iterdir():
            (data / "worlds" / world.name).symlink_to(world)
        broken = next(p for p in (data / "worlds").iterdir() if p.name.startswith("world_6."))
        broken.unlink()
        broken.write_bytes(b"<sdf><world><model name='x'><pose>not numbers</pose>")
        pathlib.Path(root, "empty").mkdir()
        yield pathlib.Path(root)


def test_a_malformed_world_file_is_named_at_make(dataset_with_a_broken_world):
    root = dataset_with_a_broken_world
    with Server(workers=1, extra=["--data-root", str(root)]) as server:
        client = Client(server.endpoint)
        reply = client.call(op="make", face="tuning", count=1,
                            config={"world_set": "barn:0,6", "data_dir": str(root / "barn")})
        assert reply["error"]["code"] == "bad_config"
        assert "barn:6 does not load" in reply["error"]["message"]
        ok = client.ok(op="make", face="tuning", count=1,
                       config={"world_set": "barn:0", "data_dir": str(root / "barn")})
        client.ok(op="reset", group=ok["group"], seed=0)
        client.close()


def test_data_dir_is_confined_to_the_data_roots_with_one_error_outside_them(dataset_with_a_broken_world):
    # Outside the served folders every refusal is alike (the server's file system is not the
    # client's to probe); inside them, and for a relative path, the refusal says what is wrong.
    root = dataset_with_a_broken_world
    with Server(workers=1, extra=["--data-root", str(root)]) as server:
        client = Client(server.endpoint)

        def refusal(requested):
            reply = client.call(op="make", face="tuning", count=1,
                                config={"world_set": "barn:0", "data_dir": requested})
            assert reply["error"]["code"] == "bad_config", requested
            return reply["error"]["message"].replace(f"'{requested}'", "'X'")

        outside = {refusal(r) for r in ("/etc", "/nonexistent", str(root / "barn" / ".." / ".."))}
        assert len(outside) == 1, outside
        assert "is outside the folders this server serves" in outside.pop()
        assert "is not a BARN dataset folder" in refusal(str(root / "empty"))
        assert "is not an existing folder" in refusal(str(root / "missing"))
        assert "is not an absolute path" in refusal("relative/path")
        client.close()
    with Server(workers=1) as server:  # no root: no client-named dataset at all
        client = Client(server.endpoint)
        reply = client.call(op="make", face="tuning", count=1,
                            config={"world_set": "barn:0", "data_dir": str(root / "barn")})
        assert reply["error"]["code"] == "bad_config" and "--data-root" in reply["error"]["message"]
        client.close()


# 9. Smaller findings.
def test_a_request_open_at_shutdown_is_answered_server_stopping():
    server = Server(workers=1)
    try:
        client = Client(server.endpoint)
        group = client.ok(op="make", face="tuning", count=256, config={"world_set": "gen:0:8"})["group"]
        client.ok(op="reset", group=group, seed=0)
        client.socket.send(msgpack.packb(
            {"op": "step", "group": group, "action": array(np.zeros((256, 4), np.float32))},
            use_bin_type=True))
        time.sleep(0.1)
        assert server.stop(signal.SIGTERM) == 0
        reply = msgpack.unpackb(client.socket.recv(), raw=False)
        assert reply["error"]["code"] == "server_stopping"
        client.close()
    finally:
        server.__exit__()


def test_error_messages_are_valid_utf8(client):
    # {"op": <str holding the bytes ff fe>}: the reply quotes the op back.
    payload = b"\x81\xa2op\xa2\xff\xfe"
    reply = client.raw(payload)  # raw=False decoding fails on invalid UTF-8
    assert reply["error"]["code"] == "unknown_op" and "\ufffd" in reply["error"]["message"]


def test_an_array_whose_size_overflows_is_refused(client):
    group = one_env_group(client)
    action = {"dtype": "float32", "shape": [2**31, 2, 2**31], "data": b""}
    reply = client.call(op="step", group=group, action=action)
    assert reply["error"]["code"] == "bad_request" and "too large" in reply["error"]["message"]


def test_a_starting_server_sweeps_the_folders_of_dead_servers():
    dead = pathlib.Path(tempfile.mkdtemp(prefix="barn-server-"))
    (dead / "supervisor.pid").write_text("2147483000\n")  # no such process
    killed = Server(workers=1)
    killed_dirs = {p for p in pathlib.Path("/tmp").glob("barn-server-*")
                   if (p / "supervisor.pid").exists()
                   and (p / "supervisor.pid").read_text().strip() == str(killed.process.pid)}
    assert len(killed_dirs) == 1
    killed.stop(signal.SIGKILL)
    with Server(workers=1):
        assert not dead.exists()
        assert not any(p.exists() for p in killed_dirs)
    killed.__exit__()
