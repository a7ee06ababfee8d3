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


def policy_bytes(dw=0.5):
    """A frozen policy (proto/POLICY.md) with one linear layer from obs:feedforward: the
    constant output (0, dw). It fits the role "compensation" under the tuning face."""
    def f32(values):
        return array(np.asarray(values, "<f4"))
    return msgpack.packb({
        "format": "barn-gym-policy", "version": 1, "face": "compensation", "face_config": {},
        "inputs": [{"key": "obs:feedforward", "size": 2}],
        "layers": [{"weight": f32(np.zeros((2, 2))), "bias": f32([0.0, dw]), "activation": "linear"}],
    }, use_bin_type=True)


class Server:
    """barn-server on an ephemeral loopback port, stopped by stop() or the context exit."""

    def __init__(self, workers=2, extra=(), bind="tcp://127.0.0.1:*", preexec_fn=None):
        exe = build_dir() / "bin" / "barn-server"
        env = dict(os.environ)
        env.pop("BARN_DATA_DIR", None)
        self.process = subprocess.Popen(
            [str(exe), "--bind", bind, "--workers", str(workers), "--log-level", "warn", *extra],
            stdout=subprocess.PIPE, text=True, env=env, preexec_fn=preexec_fn)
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

    def step_resetting_ended(self, group, action):
        """One step of the group, then a masked reset of the envs that ended (the client's
        autoreset); returns the step reply and the reset reply (None if nothing ended)."""
        reply = self.ok(op="step", group=group, action=action)
        done = unarray(reply["terminated"]) | unarray(reply["truncated"])
        reset = self.ok(op="reset", group=group, mask=array(done)) if done.any() else None
        return reply, reset

    def close(self):
        self.socket.close()
