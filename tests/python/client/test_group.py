"""barn_gym.group: batches over several servers, and recovery when a worker or a whole
server goes away (the lost episodes end truncated, with the reason in info)."""

import os
import signal
import time

import gymnasium as gym
import numpy as np
import pytest

import barn_gym
from barn_raw_client import Server
from client_helpers import SMALL_WORLDS


def test_a_batch_spread_over_two_servers_equals_one_on_one_server():
    with Server(workers=1) as a, Server(workers=1) as b:
        split = gym.make_vec("barn_gym/Compensation-v0", num_envs=3, address=[a.endpoint, b.endpoint],
                             world_set=SMALL_WORLDS)
        whole = gym.make_vec("barn_gym/Compensation-v0", num_envs=3, address=a.endpoint,
                             world_set=SMALL_WORLDS)
        assert [p.count for p in split.unwrapped._group.parts] == [2, 1]
        x, _ = split.reset(seed=3)
        y, _ = whole.reset(seed=3)
        actions = np.tile(np.array([[0.2, -0.1]], np.float32), (3, 1))
        for _ in range(7):
            x, rx, *_ = split.step(actions)
            y, ry, *_ = whole.step(actions)
        np.testing.assert_array_equal(x["pose"], y["pose"])
        np.testing.assert_array_equal(rx, ry)
        split.close()
        whole.close()


def test_a_killed_worker_ends_the_episode_truncated_with_the_reason():
    with Server(workers=1) as server:
        venv = gym.make_vec("barn_gym/Tuning-v0", num_envs=2, address=server.endpoint,
                            world_set=SMALL_WORLDS)
        venv.reset(seed=1)
        venv.step(np.zeros((2, 4)))
        connection = venv.unwrapped._group.parts[0].connection
        os.kill(connection.call("stats")["worker_pids"][0], signal.SIGKILL)
        time.sleep(0.3)
        obs, reward, terminated, truncated, info = venv.step(np.zeros((2, 4)))
        assert truncated.all() and not terminated.any()
        assert all("worker" in reason for reason in info["final_info"]["episode_lost"])
        assert venv.observation_space.contains(obs)
        obs, reward, terminated, truncated, info = venv.step(np.zeros((2, 4)))  # carries on
        assert not truncated.any()
        venv.close()


def test_a_dead_remote_server_times_out_and_a_restarted_one_is_used_again():
    with Server(workers=1) as first:
        endpoint = first.endpoint
        env = gym.make("barn_gym/Compensation-v0", address=endpoint, timeout=2, world_set=SMALL_WORLDS)
        env.reset(seed=0)
        first.stop(signal.SIGKILL)
        started = time.monotonic()
        with pytest.raises(barn_gym.ServerTimeout, match="no reply from"):
            env.step(np.zeros(2))
        assert time.monotonic() - started < 10, "the timeout bounds the wait"
    with Server(workers=1, bind=endpoint) as second:
        obs, reward, terminated, truncated, info = env.step(np.zeros(2))
        assert truncated and "server restarted" in info["episode_lost"]
        env.reset(seed=0)
        env.step(np.zeros(2))
        # A restart between two requests shows as an unknown group: recovered the same way.
        second.stop(signal.SIGKILL)
    with Server(workers=1, bind=endpoint):
        obs, reward, terminated, truncated, info = env.step(np.zeros(2))
        assert truncated and "no env group" in info["episode_lost"]
        env.reset(seed=0)
        env.close()

