"""A batch of server-side envs of one face, spread over one or more servers.

This is where the client keeps the protocol's promises to gymnasium: batched reset and
step (one request per server, all sent before any reply is awaited), per-env seeds, and
recovery. An env group lost on the server (a worker died, or the server restarted and no
longer knows the group) is made again on the spot; the envs that were in it end their
episode as truncated, with the reason in info["episode_lost"]. A server that has gone
(exited, or silent past the timeout) raises ServerUnavailable / ServerTimeout for the
request in flight; the next request makes the group again, restarting the auto-started
local server if that is the one that died.
"""

import numpy as np

from barn_gym import errors, wire
from barn_gym.config import face_config, read_policy
from barn_gym.connection import DEFAULT_TIMEOUT, Connection
from barn_gym.local_server import shared_local_server
from barn_gym.spaces import config_fields, short_key

_LOST_ERRORS = (errors.WorkerLost, errors.UnknownGroup)
_GONE_ERRORS = (errors.ServerUnavailable, errors.ServerTimeout)


def _addresses(address):
    if address is None:
        return [None]
    if isinstance(address, str):
        return [address]
    addresses = list(address)
    if not addresses or not all(isinstance(a, str) for a in addresses):
        raise errors.BadRequest(f"address must be an endpoint string or a list of them, got {address!r}")
    return addresses


class _Part:
    """The envs [start, start + count) of the batch, as one group on one server."""

    def __init__(self, address, start, count):
        self.address = address  # None: the auto-started local server
        self.start, self.count = start, count
        self.connection = None
        self.group = None
        self.broken = None  # why the last request failed with the server gone

    @property
    def rows(self):
        return slice(self.start, self.start + self.count)


class EnvGroup:
    def __init__(self, env_id, face, count, kwargs, address=None, timeout=DEFAULT_TIMEOUT,
                 server_workers=None, server_executable=None):
        """`kwargs` are the env's face kwargs, checked against the server's spec here."""
        if not isinstance(count, (int, np.integer)) or isinstance(count, bool) or count < 1:
            raise errors.BadRequest(f"the number of envs must be a positive integer, got {count!r}")
        self.face, self.count = face, int(count)
        self.timeout = timeout
        self._server_workers, self._server_executable = server_workers, server_executable
        addresses = _addresses(address)
        # Envs split as evenly as the servers allow, earlier servers taking the remainder.
        per, extra = divmod(self.count, len(addresses))
        self.parts, start = [], 0
        for k, a in enumerate(addresses):
            n = per + (k < extra)
            if n:
                self.parts.append(_Part(a, start, n))
                start += n
        self.spec = None
        self.last_obs = None   # {short key: (count, ...)}, the newest observation of every env
        self.last_info = None
        self.closed = False
        try:
            first = self._connect(self.parts[0])
            fields = config_fields(first.call("spec", face=face)["spec"])
            self.config, policies = face_config(env_id, face, fields, kwargs)
            self.policies = {role: read_policy(role, p) for role, p in policies.items()}
            for part in self.parts:
                self._make(part)
        except BaseException:
            self.close()
            raise

    # -- connection and group management -------------------------------------------------
    def _connect(self, part):
        if part.connection is not None:
            return part.connection
        if part.address is None:
            server = shared_local_server(self._server_workers, self._server_executable)
            part.connection = Connection(server.endpoint, self.timeout, server=server)
        else:
            part.connection = Connection(part.address, self.timeout)
        return part.connection

    def _make(self, part):
        """(Re)makes the part's group, with its policies; resets the connection if needed."""
        if part.connection is not None and part.connection.server is not None \
                and not part.connection.server.alive():
            part.connection.close()
            part.connection = None  # the local server died: the next connect restarts it
        connection = self._connect(part)
        try:
            reply = connection.call("make", face=self.face, count=part.count, config=self.config)
            part.group = reply["group"]
            for role, policy in self.policies.items():
                connection.call("load_policy", group=part.group, role=role, policy=policy)
        except _GONE_ERRORS as error:
            part.broken = str(error)
            raise
        part.broken = None
        if self.spec is None:
            self.spec = reply["spec"]
            self._short_keys = {a["key"]: short_key(a["key"])
                                for a in self.spec["observation"] + self.spec["info"]}
            self._no_loss = np.full(self.count, "", dtype=object)

    def _calls(self, requests):
        """Sends {part: (op, fields)} to every part first, then collects the replies.
        Returns {part: reply or exception}."""
        sent, results = [], {}
        for part, (op, fields) in requests.items():
            try:
                sent.append((part, op, part.connection.send(op, group=part.group, **fields)))
            except errors.BarnGymError as error:
                results[part] = error
        for part, op, request_id in sent:
            try:
                results[part] = part.connection.receive(request_id, op)
            except errors.BarnGymError as error:
                results[part] = error
        return results

    def _raise_gone(self, results):
        """Marks parts whose server went away and raises the first such error."""
        first = None
        for part, result in results.items():
            if isinstance(result, _GONE_ERRORS):
                part.broken = str(result)
                first = first or result
        if first is not None:
            raise first
        for result in results.values():
            if isinstance(result, errors.BarnGymError) and not isinstance(result, _LOST_ERRORS):
                raise result

    # -- decoding ------------------------------------------------------------------------
    def _decode(self, reply, obs, info, rows):
        short = self._short_keys
        for key, array in reply["obs"].items():
            obs[short[key]][rows] = wire.unpack_array(array)
        for key, value in reply["info"].items():
            info[short[key]][rows] = value if isinstance(value, list) else wire.unpack_array(value)

    def _empty(self):
        obs = {short_key(a["key"]): np.zeros((self.count, *a["shape"]), np.float32)
               for a in self.spec["observation"]}
        info = {}
        for a in self.spec["info"]:
            dtype = {"bool": np.bool_, "float64": np.float64, "str": object}[a["dtype"]]
            info[short_key(a["key"])] = np.zeros((self.count, *a["shape"]), dtype) \
                if dtype is not object else np.full(self.count, "", dtype=object)
        return obs, info

    # -- the batch operations -------------------------------------------------------------
    def _repair(self):
        """Makes again every part whose server went away; returns {part: why}."""
        repaired = {}
        for part in self.parts:
            if part.broken is not None:
                why = part.broken
                self._make(part)
                repaired[part] = f"server restarted after: {why}"
        return repaired

    def reset(self, seeds=None, mask=None, options=None):
        """Resets the envs under `mask` (all by default); returns (obs, info) of all envs.
        `seeds` and `options` hold one entry (or None) per env of the batch."""
        self._check_open()
        self._repair()
        mask = np.ones(self.count, bool) if mask is None else np.asarray(mask, bool)
        requests = {}
        for part in self.parts:
            rows = range(part.start, part.start + part.count)
            if self.last_obs is not None and not mask[part.rows].any():
                continue  # nothing to reset there: its rows are the cached ones
            fields = {"mask": wire.pack_array(mask[part.rows])}
            if seeds is not None:
                fields["seeds"] = [None if seeds[j] is None else int(seeds[j]) for j in rows]
            if options is not None:
                fields["options"] = [options[j] for j in rows]
            requests[part] = ("reset", fields)
        results = self._calls(requests)
        for part, result in list(results.items()):
            if isinstance(result, _LOST_ERRORS):
                # Made again, its envs have never been reset: reset all of them.
                self._make(part)
                fields = dict(requests[part][1], mask=wire.pack_array(np.ones(part.count, bool)))
                results.update(self._calls({part: ("reset", fields)}))
        self._raise_gone(results)
        obs, info = (self.last_obs, self.last_info) if self.last_obs is not None else self._empty()
        for part, reply in results.items():
            self._decode(reply, obs, info, part.rows)
        self.last_obs, self.last_info = obs, info
        return obs, info

    def step(self, actions):
        """Steps every env; returns (obs, reward, terminated, truncated, info, lost) with
        `lost` the envs whose episode was lost (truncated, info["episode_lost"] says why)."""
        self._check_open()
        lost_reason = [""] * self.count
        for part, why in self._repair().items():
            lost_reason[part.rows] = [why] * part.count
        requests = {part: ("step", {"action": wire.pack_array(actions[part.rows])})
                    for part in self.parts if not lost_reason[part.start]}
        results = self._calls(requests)
        self._raise_gone(results)
        for part, result in list(results.items()):
            if isinstance(result, _LOST_ERRORS):
                lost_reason[part.rows] = [str(result)] * part.count
                del results[part]
                self._make(part)
        obs, info = self.last_obs, self.last_info
        reward = np.zeros(self.count, np.float64)
        terminated = np.zeros(self.count, bool)
        truncated = np.zeros(self.count, bool)
        for part, reply in results.items():
            self._decode(reply, obs, info, part.rows)
            reward[part.rows] = wire.unpack_array(reply["reward"])
            terminated[part.rows] = wire.unpack_array(reply["terminated"])
            truncated[part.rows] = wire.unpack_array(reply["truncated"])
        if any(lost_reason):
            lost = np.array([bool(r) for r in lost_reason])
            truncated |= lost  # a lost episode keeps its last observation and ends truncated
            info["episode_lost"] = np.asarray(lost_reason, dtype=object)
        else:
            lost = np.zeros(self.count, bool)
            info["episode_lost"] = self._no_loss
        return obs, reward, terminated, truncated, info, lost

    def render(self, envs=None):
        """RGB frames (k, height, width, 3) uint8 of the envs asked for (all by default)."""
        self._check_open()
        envs = list(range(self.count)) if envs is None else [int(j) for j in envs]
        for j in envs:
            if not 0 <= j < self.count:
                raise errors.BadRequest(f"render: env {j} is outside the batch of {self.count}")
        frames = {}
        for part in self.parts:
            mine = [j for j in envs if part.start <= j < part.start + part.count]
            if mine:
                reply = part.connection.call("render", group=part.group,
                                             envs=[j - part.start for j in mine])
                frames.update(zip(mine, wire.unpack_array(reply["frames"])))
        return np.stack([frames[j] for j in envs])

    def load_policy(self, role, policy):
        """Loads a frozen policy file (path or bytes) into every env; kept for re-makes."""
        self._check_open()
        data = read_policy(role, policy)
        for part in self.parts:
            part.connection.call("load_policy", group=part.group, role=role, policy=data)
        self.policies[role] = data

    def close(self):
        if self.closed:
            return
        self.closed = True
        for part in self.parts:
            if part.connection is None:
                continue
            try:
                if part.group is not None and part.broken is None:
                    part.connection.call("close", group=part.group)
            except errors.BarnGymError:
                pass  # the group is gone with its server, or will be reclaimed when idle
            part.connection.close()
            part.connection = None

    def _check_open(self):
        if self.closed:
            raise errors.BadRequest("the env is closed")
