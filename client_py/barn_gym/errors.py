"""The client's exceptions: one flat family under BarnGymError.

Server error replies map one-to-one onto a class by their code (proto/PROTOCOL.md); the
client adds its own for what happens before or around a reply (no server binary, a dead
or silent server). Where a builtin exception fits, the class is also one of those, so that
`except ValueError` still catches a bad action.
"""

from __future__ import annotations

from typing import Any


class BarnGymError(Exception):
    """Base of everything barn_gym raises on purpose."""

    code = "error"

    def __init__(self, message: str, *, address: str | None = None, op: str | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.address = address
        self.op = op


class ServerNotFound(BarnGymError, FileNotFoundError):
    """No barn-server executable to start (see barn_gym.local_server for where it looks)."""

    code = "server_not_found"


class ServerStartFailed(BarnGymError, RuntimeError):
    """barn-server was found but did not come up."""

    code = "server_start_failed"


class ServerUnavailable(BarnGymError, ConnectionError):
    """The server went away: it exited, or its socket cannot be used."""

    code = "server_unavailable"


class ServerTimeout(BarnGymError, TimeoutError):
    """No reply within the timeout (the server may be dead, overloaded or unreachable)."""

    code = "timeout"


class BadMessage(BarnGymError, ValueError):
    code = "bad_message"


class TooLarge(BarnGymError, ValueError):
    code = "too_large"


class UnknownOp(BarnGymError, ValueError):
    code = "unknown_op"


class VersionMismatch(BarnGymError, RuntimeError):
    code = "version_mismatch"


class BadRequest(BarnGymError, ValueError):
    code = "bad_request"


class BadConfig(BarnGymError, ValueError):
    """An unknown kwarg or an invalid config value; the message names it."""

    code = "bad_config"


class InvalidAction(BarnGymError, ValueError):
    """An action of the wrong shape or dtype, or with NaN or infinite values."""

    code = "invalid_action"


class UnknownGroup(BarnGymError, RuntimeError):
    code = "unknown_group"


class WorkerLost(BarnGymError, RuntimeError):
    code = "worker_lost"


class BadPolicy(BarnGymError, ValueError):
    code = "bad_policy"


class LimitExceeded(BarnGymError, RuntimeError):
    """A server limit (groups or envs per connection or in total, unread replies, queued
    requests) would be passed; the message names the limit and its barn-server flag."""

    code = "limit_exceeded"


class ServerStopping(BarnGymError, ConnectionError):
    """The server shut down while the request was open; its groups are gone."""

    code = "server_stopping"


class InternalServerError(BarnGymError, RuntimeError):
    code = "internal"


_BY_CODE: dict[str, type[BarnGymError]] = {cls.code: cls for cls in (
    BadMessage, TooLarge, UnknownOp, VersionMismatch, BadRequest, BadConfig, InvalidAction,
    UnknownGroup, WorkerLost, BadPolicy, LimitExceeded, ServerStopping, InternalServerError)}


def from_reply(error: dict[str, Any], *, address: str | None = None,
               op: str | None = None) -> BarnGymError:
    """The exception for a server error reply's {"code", "message"}."""
    code = error.get("code", "internal")
    cls = _BY_CODE.get(code, InternalServerError)
    return cls(f"{op}: {error.get('message', '')} [{code}]" if op else error.get("message", ""),
               address=address, op=op)
