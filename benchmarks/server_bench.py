"""barn-server throughput and latency over the raw protocol, beside the same envs stepped
in-process (barn-bench's BM_FaceStepInProcess, run here in the same session).

    .venv/bin/python benchmarks/server_bench.py [--out benchmarks/results/LABEL/server_bench.txt]

Reports the median round trip of ping and of a one-env step, and env-steps/s of batched
steps for both faces at batch 1, 16, 64 and 256 with 1 and 2 workers.
"""

import argparse
import json
import pathlib
import statistics
import subprocess
import sys
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "python"))
from barn_paths import build_dir  # noqa: E402
from barn_raw_client import Client, Server, array  # noqa: E402
from bench_report import emit  # noqa: E402

FACES = {"tuning": 4, "compensation": 2}
BATCHES = [1, 16, 64, 256]


def median_time(fn, repeats):
    samples = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        samples.append(time.perf_counter() - t)
    return statistics.median(samples)


def server_rates(workers):
    rows = {}
    with Server(workers=workers) as server:
        c = Client(server.endpoint)
        ping = median_time(lambda: c.ok(op="ping"), 300)
        group = c.ok(op="make", face="compensation", count=1, seed=1)["group"]
        c.ok(op="reset", group=group)
        one = array(np.zeros((1, 2), np.float32))
        samples = []
        for _ in range(300):  # timed steps only; the reset after each 5-step episode is not
            t = time.perf_counter()
            reply = c.ok(op="step", group=group, action=one)
            samples.append(time.perf_counter() - t)
            if reply["truncated"]["data"] != b"\x00" or reply["terminated"]["data"] != b"\x00":
                c.ok(op="reset", group=group)
        step1 = statistics.median(samples)
        c.ok(op="close", group=group)
        for face, width in FACES.items():
            for batch in BATCHES:
                group = c.ok(op="make", face=face, count=batch, seed=2)["group"]
                c.ok(op="reset", group=group)
                action = array(np.zeros((batch, width), np.float32))
                steps = max(5, {"tuning": 80, "compensation": 2000}[face] // batch)
                # Compensation steps are 5-step episodes: the resets are counted in, as the
                # in-process loop counts its own. Median of three timed runs.
                rates = []
                for _ in range(3):
                    t = time.perf_counter()
                    for _ in range(steps):
                        c.step_resetting_ended(group, action)
                    rates.append(batch * steps / (time.perf_counter() - t))
                rows[(face, batch)] = statistics.median(rates)
                c.ok(op="close", group=group)
        c.close()
        server.stop()
    return ping, step1, rows


def in_process_rates():
    exe = build_dir() / "bin" / "barn-bench"
    out = subprocess.run([str(exe), "--benchmark_filter=BM_FaceStepInProcess", "--benchmark_format=json"],
                         capture_output=True, text=True, check=True).stdout
    rates = {}
    for b in json.loads(out)["benchmarks"]:
        face, batch = b["name"].split("/")[1:3]
        rates[(face, int(batch))] = b["items_per_second"]
    return rates


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--out")
    args = parser.parse_args()
    inproc = in_process_rates()
    lines = ["env-steps/s, median of 3 timed runs; in-process = barn-bench BM_FaceStepInProcess, one core,",
             "no transport; overhead = in-process rate / 1-worker rate - 1 (the server's worker also has one",
             "core, but shares the machine's 2 with the supervisor and this client)", ""]
    results = {w: server_rates(w) for w in (1, 2)}
    for w, (ping, step1, _) in results.items():
        lines.append(f"{w} worker(s): ping round trip {ping * 1e6:.0f} us, "
                     f"one-env compensation step {step1 * 1e6:.0f} us")
    lines.append("")
    lines.append(f"{'face':<13} {'batch':>5} {'in-process':>11} {'1 worker':>9} {'overhead':>8} {'2 workers':>9}")
    for face in FACES:
        for batch in BATCHES:
            base = inproc[(face, batch)]
            one, two = results[1][2][(face, batch)], results[2][2][(face, batch)]
            lines.append(f"{face:<13} {batch:>5} {base:>11.0f} {one:>9.0f} {100 * (base / one - 1):>7.1f}% {two:>9.0f}")
    emit(lines, args.out)


if __name__ == "__main__":
    main()
