"""Load with an attacker: 8 well-behaved clients x 64 compensation envs step a barn-server
(2 workers, default limits) for the whole run; for its second half an adversarial client
cycles through the attacks of the hardening issue. Reports the clients' errors (goal: none),
their step latency p50/p99 without and with the attacker, the supervisor's and workers' RSS
sampled every second (goal: flat), and each attack with the error it got (goal: its named
error every time).

    .venv/bin/python benchmarks/load_bench.py [--seconds 600] [--out FILE]
"""

from __future__ import annotations

import argparse
import contextlib
import os
import pathlib
import platform
import random
import subprocess
import sys
import threading
import time
from collections import Counter, defaultdict

import msgpack
import numpy as np
import zmq
from bench_report import emit

ROOT = pathlib.Path(__file__).resolve().parents[1]
CLIENTS, ENVS = 8, 64


def wire(a):
    a = np.ascontiguousarray(a)
    return {"dtype": a.dtype.name, "shape": list(a.shape), "data": a.tobytes()}


def unwire(a):
    return np.frombuffer(a["data"], np.dtype(a["dtype"])).reshape(a["shape"])


class Raw:
    def __init__(self, context, endpoint, timeout_ms=120000, **options):
        self.socket = context.socket(zmq.DEALER)
        self.socket.setsockopt(zmq.LINGER, 0)
        self.socket.setsockopt(zmq.RCVTIMEO, timeout_ms)
        for key, value in options.items():
            self.socket.setsockopt(getattr(zmq, key), value)
        self.socket.connect(endpoint)

    def call(self, payload=None, **request):
        self.socket.send(payload if payload is not None else msgpack.packb(request, use_bin_type=True))
        return msgpack.unpackb(self.socket.recv(), raw=False)

    def close(self):
        self.socket.close()


def code(reply):
    return "ok" if reply.get("ok") else reply["error"]["code"]


def rss_mib(pid):
    try:
        for line in pathlib.Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    except OSError:
        pass
    return float("nan")


def good_client(context, endpoint, index, stop, attacker_on, latencies, errors):
    client = Raw(context, endpoint)
    rng = np.random.default_rng(index)
    made = client.call(op="make", face="compensation", count=ENVS, seed=index,
                       config={"world_set": "default"})
    if code(made) != "ok":
        errors.append(f"client {index} make: {made}")
        return
    group = made["group"]
    client.call(op="reset", group=group, seed=index)
    while not stop.is_set():
        action = wire(rng.uniform(-1, 1, (ENVS, 2)).astype(np.float32))
        start = time.monotonic()
        reply = client.call(op="step", group=group, action=action)
        latencies["attacked" if attacker_on.is_set() else "quiet"].append(time.monotonic() - start)
        if code(reply) != "ok":
            errors.append(f"client {index} step: {reply['error']}")
            continue
        done = unwire(reply["terminated"]) | unwire(reply["truncated"])
        if done.any():
            reset = client.call(op="reset", group=group, mask=wire(done))
            if code(reset) != "ok":
                errors.append(f"client {index} reset: {reset['error']}")
    client.call(op="close", group=group)
    client.close()


def attacks(context, endpoint):
    """Each attack: (name, expected code, function returning the code it got)."""
    def with_client(f, **options):
        def run():
            c = Raw(context, endpoint, timeout_ms=60000, **options)
            try:
                return f(c)
            finally:
                c.close()
        return run

    def one_env(c):
        group = c.call(op="make", face="tuning", count=1, config={"world_set": "gen:0:4"})["group"]
        c.call(op="reset", group=group, seed=0)
        return group

    def repeated_render(c):
        return code(c.call(op="render", group=one_env(c), envs=[0] * 3000))

    def huge_group(c):
        return code(c.call(op="make", face="tuning", count=5000))

    def group_flood(c):
        got = "ok"
        for _ in range(100):
            got = code(c.call(op="make", face="compensation", count=1, config={"world_set": "gen:0:2"}))
            if got != "ok":
                break
        return got  # the connection's groups go with the reclaim; the cap stopped the flood

    def slow_reader(c):
        group = one_env(c)
        slow = Raw(context, endpoint, RCVHWM=1, RCVBUF=65536)
        request = msgpack.packb({"op": "render", "group": group}, use_bin_type=True)
        for _ in range(400):  # 190 MB of frames asked for, none read for a while
            slow.socket.send(request)
        time.sleep(2.0)
        codes = Counter(code(msgpack.unpackb(slow.socket.recv(), raw=False)) for _ in range(400))
        slow.close()
        return "limit_exceeded" if codes["limit_exceeded"] else "ok"

    def foreign_group(c):
        return code(c.call(op="step", group=random.randrange(1, 1 << 53),
                           action=wire(np.zeros((1, 2), np.float32))))

    def connection_flood(c):
        flood = []
        for _ in range(300):
            s = context.socket(zmq.DEALER)
            s.setsockopt(zmq.LINGER, 0)
            s.connect(endpoint)
            with contextlib.suppress(zmq.Again):
                s.send(msgpack.packb({"op": "ping"}), zmq.NOBLOCK)
            flood.append(s)
        time.sleep(1.0)
        for s in flood:
            s.close()
        return code(c.call(op="ping"))

    def bad_world_index(c):
        group = c.call(op="make", face="tuning", count=2, config={"world_set": "gen:0:4"})["group"]
        return code(c.call(op="reset", group=group, options=[None, {"world_index": 4}]))

    def probe_files(c):
        return code(c.call(op="make", face="tuning", count=1,
                           config={"world_set": "barn:0", "data_dir": "/etc"}))

    def bad_utf8(c):
        return code(c.call(payload=b"\x81\xa2op\xa2\xff\xfe"))

    def overflow(c):
        return code(c.call(op="step", group=one_env(c),
                           action={"dtype": "float32", "shape": [2**31, 2, 2**31], "data": b""}))

    def too_large(c):
        return code(c.call(op="ping", padding=b"\0" * (65 << 20)))

    return [
        ("render of one env 3000 times", "bad_request", with_client(repeated_render)),
        ("a 5000-env group", "limit_exceeded", with_client(huge_group)),
        ("100 groups on one connection", "limit_exceeded", with_client(group_flood)),
        ("400 unread renders (slow reader)", "limit_exceeded", with_client(slow_reader)),
        ("step of a guessed group handle", "unknown_group", with_client(foreign_group)),
        ("300 connections at once", "ok", with_client(connection_flood)),
        ("reset with a bad world_index", "bad_request", with_client(bad_world_index)),
        ("data_dir=/etc", "bad_config", with_client(probe_files)),
        ("op of invalid UTF-8", "unknown_op", with_client(bad_utf8)),
        ("array size overflowing int64", "bad_request", with_client(overflow)),
        ("a 65 MiB request", "too_large", with_client(too_large)),
    ]


def attacker(context, endpoint, stop, results):
    plan = attacks(context, endpoint)
    while not stop.is_set():
        for name, expected, run in plan:
            if stop.is_set():
                break
            try:
                got = run()
            except zmq.Again:
                got = "timeout"
            results[name].append((expected, got))


def percentile(values, q):
    return float(np.percentile(values, q)) * 1000 if values else float("nan")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seconds", type=float, default=600)
    parser.add_argument("--out", type=pathlib.Path)
    args = parser.parse_args()
    if args.seconds < 20:
        parser.error("--seconds must be at least 20")
    exe = pathlib.Path(os.environ.get("BARN_BUILD_DIR", ROOT / "build")) / "bin" / "barn-server"
    server = subprocess.Popen([str(exe), "--bind", "tcp://127.0.0.1:*", "--workers", "2",
                               "--log-level", "error", "--idle-timeout", "30"],
                              stdout=subprocess.PIPE, text=True)
    endpoint = server.stdout.readline().split()[-1]
    context = zmq.Context()
    monitor = Raw(context, endpoint)
    stop, attacker_on, attacker_stop = threading.Event(), threading.Event(), threading.Event()
    latencies, errors = defaultdict(list), []
    clients = [threading.Thread(target=good_client,
                                args=(context, endpoint, k, stop, attacker_on, latencies, errors))
               for k in range(CLIENTS)]
    results = defaultdict(list)
    adversary = threading.Thread(target=attacker, args=(context, endpoint, attacker_stop, results))
    rss = defaultdict(lambda: defaultdict(list))  # phase -> process -> MiB
    for t in clients:
        t.start()
    start = time.monotonic()
    while time.monotonic() - start < args.seconds:
        phase = "attacked" if attacker_on.is_set() else "quiet"
        if not attacker_on.is_set() and time.monotonic() - start > args.seconds / 2:
            attacker_on.set()
            adversary.start()
        stats = monitor.call(op="stats")
        rss[phase]["supervisor"].append(rss_mib(server.pid))
        for k, pid in enumerate(stats["worker_pids"]):
            rss[phase][f"worker {k}"].append(rss_mib(pid))
        time.sleep(1.0)
    attacker_stop.set()
    adversary.join()
    stop.set()
    for t in clients:
        t.join()
    final = monitor.call(op="stats")
    monitor.close()
    server.terminate()
    server.wait(timeout=20)
    lines = [
        f"# load_bench.py --seconds {args.seconds:g}: {CLIENTS} clients x {ENVS} compensation envs, "
        "barn-server --workers 2 (default limits); the attacker runs in the second half",
        f"# machine: {platform.machine()}, {os.cpu_count()} cores, {platform.platform()}, "
        f"{time.strftime('%Y-%m-%d')}",
        f"client errors: {len(errors)}" + (f" (first: {errors[0]})" if errors else ""),
    ]
    for phase in ("quiet", "attacked"):
        v = latencies[phase]
        lines.append(f"step latency {phase:8s}: {len(v)} steps, p50 {percentile(v, 50):.1f} ms, "
                     f"p99 {percentile(v, 99):.1f} ms")
    for phase in ("quiet", "attacked"):
        for process, values in sorted(rss[phase].items()):
            lines.append(f"RSS {phase:8s} {process:10s}: min {min(values):7.1f} MiB, "
                         f"max {max(values):7.1f} MiB, last {values[-1]:7.1f} MiB")
    lines.append(f"server errors by code: {final.get('errors_by_code')}")
    lines.append("attacks (expected -> got, times):")
    all_named = True
    for name, outcomes in results.items():
        counts = Counter(got for _, got in outcomes)
        expected = outcomes[0][0]
        all_named &= set(counts) == {expected}
        lines.append(f"  {name:34s} {expected:15s} -> {dict(counts)}")
    lines.append(f"every attack got its named error: {all_named}")
    emit(lines, args.out)
    return 0 if not errors and all_named else 1


if __name__ == "__main__":
    sys.exit(main())
