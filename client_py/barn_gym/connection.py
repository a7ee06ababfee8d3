"""One client connection to a barn-server: a ZeroMQ DEALER socket, requests tagged with an
id, replies waited for with a timeout. Errors come back as barn_gym.errors exceptions."""

from __future__ import annotations

import itertools
import time
from typing import TYPE_CHECKING, Any

import zmq

from barn_gym import errors, wire
from barn_gym._types import Message
from barn_gym.config import positive_seconds

if TYPE_CHECKING:
    from barn_gym.local_server import LocalServer
    from barn_gym.security import CurveKeys

PROTOCOL_VERSION = 1
DEFAULT_TIMEOUT = 60.0  # s for one request; a large tuning batch takes seconds per step
_POLL_SLICE_MS = 100    # how often a wait checks that an auto-started server is alive
_ZERO_COPY_BYTES = 1 << 16


class Connection:
    """Talks to the server at `address`. `server` is the LocalServer behind it, if the
    client started one: a wait then fails as soon as that process has exited, instead of
    running into the timeout. `curve`: the keys for a server that requires CURVE."""

    def __init__(self, address: str, timeout: float = DEFAULT_TIMEOUT, server: LocalServer | None = None,
                 context: zmq.Context[Any] | None = None, curve: CurveKeys | None = None) -> None:
        if not isinstance(address, str) or "://" not in address:
            raise errors.BadRequest(
                f"address must be a ZeroMQ endpoint such as 'tcp://127.0.0.1:5555', got {address!r}")
        self.address = address
        self.timeout = positive_seconds("timeout", timeout)
        self.server = server
        self.curve = curve
        self._context = context or zmq.Context.instance()
        self._ids = itertools.count(1)
        self._socket: zmq.Socket[bytes] | None = None
        self._open()
        try:
            self.hello = self.call("hello", protocol=PROTOCOL_VERSION)
        except BaseException:
            self.close()
            raise

    def _open(self) -> None:
        socket: zmq.Socket[bytes] = self._context.socket(zmq.DEALER)
        socket.setsockopt(zmq.LINGER, 0)
        if self.curve is not None:
            self.curve.apply(socket)
        try:
            socket.connect(self.address)
        except zmq.ZMQError as error:
            socket.close()
            raise errors.ServerUnavailable(f"cannot connect to {self.address}: {error}",
                                           address=self.address) from error
        self._socket = socket

    def _reopen(self) -> None:
        """A fresh socket: drops whatever a timed-out request may still deliver."""
        if self._socket is not None:
            self._socket.close()
        self._open()

    def _live_socket(self) -> zmq.Socket[bytes]:
        if self._socket is None:
            raise errors.ServerUnavailable(f"the connection to {self.address} is closed",
                                           address=self.address)
        return self._socket

    def send(self, op: str, **fields: Any) -> int:
        """Sends one request; returns its id for receive()."""
        request_id = next(self._ids)
        message = {"op": op, "id": request_id}
        message.update(fields)
        try:
            payload = wire.encode(message)
            # Zero-copy pays off only for large messages; small ones are cheaper copied.
            socket = self._live_socket()
            if len(payload) < _ZERO_COPY_BYTES:
                socket.send(payload)
            else:
                socket.send(payload, copy=False)
        except zmq.ZMQError as error:
            raise errors.ServerUnavailable(f"{op}: cannot send to {self.address}: {error}",
                                           address=self.address, op=op) from error
        return request_id

    def receive(self, request_id: int, op: str, timeout: float | None = None) -> Message:
        """The reply to request `request_id`; raises its error. `timeout` (s) overrides the
        connection's."""
        timeout = self.timeout if timeout is None else timeout
        deadline = time.monotonic() + timeout
        while True:
            remaining_ms = (deadline - time.monotonic()) * 1000
            if remaining_ms <= 0:
                self._reopen()
                hint = ("is the server running, with the public key given, and is this client's key "
                        "authorised?" if self.curve is not None else
                        "is the server running? does it require CURVE keys?")
                raise errors.ServerTimeout(
                    f"{op}: no reply from {self.address} within {timeout:g} s "
                    f"({hint} raise timeout= for large batches)",
                    address=self.address, op=op)
            socket = self._live_socket()
            if socket.poll(min(_POLL_SLICE_MS, max(1, int(remaining_ms))), zmq.POLLIN):
                reply = wire.decode(socket.recv())
                if not isinstance(reply, dict) or reply.get("id") != request_id:
                    continue  # the late answer to a request that timed out
                if not reply.get("ok"):
                    raise errors.from_reply(reply.get("error", {}), address=self.address, op=op)
                return dict(reply)
            if self.server is not None and not self.server.alive():
                self._reopen()
                raise errors.ServerUnavailable(
                    f"{op}: the local barn-server (pid {self.server.pid}) "
                    f"{self.server.exit_description()} while serving this request",
                    address=self.address, op=op)

    def call(self, op: str, timeout: float | None = None, **fields: Any) -> Message:
        return self.receive(self.send(op, **fields), op, timeout)

    def close(self) -> None:
        if self._socket is not None:
            self._socket.close()
            self._socket = None
