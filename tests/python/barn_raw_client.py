"""A minimal raw-protocol client for the tests: pyzmq + msgpack + numpy, nothing of the
project's own Python package (that is what these tests check the server against)."""

import os
import signal
import subprocess

import msgpack
import numpy as np
import zmq

from barn_paths import build_dir


def array(a):
    a = np.ascontiguousarray(a)
    return {"dtype": a.dtype.name, "shape": list(a.shape), "data": a.tobytes()}


def unarray(a):
    return np.frombuffer(a["data"], np.dtype(a["dtype"])).reshape(a["shape"])


class Server:
    """barn-server on an ephemeral loopback port, stopped by stop() or the context exit."""

    def __init__(self, workers=2, extra=(), bind="tcp://127.0.0.1:*"):
        exe = build_dir() / "bin" / "barn-server"
        env = dict(os.environ)
        env.pop("BARN_DATA_DIR", None)
        self.process = subprocess.Popen(
            [str(exe), "--bind", bind, "--workers", str(workers), "--log-level", "warn", *extra],
            stdout=subprocess.PIPE, text=True, env=env)
        line = self.process.stdout.readline()
        if not line.startswith("listening on "):
            self.process.kill()
            raise RuntimeError(f"barn-server did not start: {line!r}")
        self.endpoint = line.split()[-1]

    def stop(self, sig=signal.SIGTERM):
        if self.process.poll() is None:
            self.process.send_signal(sig)
        code = self.process.wait(timeout=20)
        self.process.stdout.close()
        return code

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        if self.process.poll() is None:
            self.process.kill()
            self.process.wait(timeout=20)
        self.process.stdout.close()


class Client:
    def __init__(self, endpoint, timeout_ms=30000):
        self.context = zmq.Context.instance()
        self.socket = self.context.socket(zmq.DEALER)
        self.socket.setsockopt(zmq.RCVTIMEO, timeout_ms)
        self.socket.setsockopt(zmq.LINGER, 0)
        self.socket.connect(endpoint)

    def raw(self, payload: bytes):
        self.socket.send(payload)
        return msgpack.unpackb(self.socket.recv(), raw=False)

    def call(self, **request):
        return self.raw(msgpack.packb(request, use_bin_type=True))

    def ok(self, **request):
        reply = self.call(**request)
        assert reply["ok"], reply
        return reply

    def close(self):
        self.socket.close()
