"""barn_gym.group: batches over several servers, and recovery when a worker or a whole
server goes away (the lost episodes end truncated, with the reason in info)."""

import os
import signal
import time

import gymnasium as gym
import numpy as np
import pytest
from barn_raw_client import Server
from client_helpers import SMALL_WORLDS

import barn_gym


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


def _kill_worker(venv):
    connection = venv.unwrapped._group.parts[0].connection
    os.kill(connection.call("stats")["worker_pids"][0], signal.SIGKILL)
    time.sleep(0.3)


def test_a_killed_worker_ends_the_episode_truncated_with_the_reason():
    with Server(workers=1) as server:
        venv = gym.make_vec("barn_gym/Tuning-v0", num_envs=2, address=server.endpoint,
                            world_set=SMALL_WORLDS)
        venv.reset(seed=1)
        venv.step(np.zeros((2, 4)))
        _kill_worker(venv)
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
        assert truncated and "no reply from" in info["episode_lost"]
        assert "made the env group again" in info["episode_lost"]
        env.reset(seed=0)
        env.step(np.zeros(2))
        # A restart between two requests shows as an unknown group: recovered the same way.
        second.stop(signal.SIGKILL)
    with Server(workers=1, bind=endpoint):
        obs, reward, terminated, truncated, info = env.step(np.zeros(2))
        assert truncated and "no env group" in info["episode_lost"]
        env.reset(seed=0)
        env.close()



def test_envs_made_again_do_not_all_run_the_same_episode():
    with Server(workers=1) as server:
        venv = gym.make_vec("barn_gym/Tuning-v0", num_envs=4, address=server.endpoint,
                            world_set="gen:0:50")
        venv.reset(seed=1)
        _kill_worker(venv)
        _, _, _, truncated, _ = venv.step(np.zeros((4, 4)))  # lost, then autoreset
        assert truncated.all()
        assert len(set(venv.unwrapped.world_ids)) > 1, venv.unwrapped.world_ids
        venv.close()


def test_a_group_lost_during_a_partial_reset_reports_the_envs_it_restarted():
    with Server(workers=1) as server:
        venv = gym.make_vec("barn_gym/Compensation-v0", num_envs=3, address=server.endpoint,
                            world_set=SMALL_WORLDS)
        venv.reset(seed=1)
        venv.step(np.zeros((3, 2)))
        _kill_worker(venv)
        obs, info = venv.reset(options={"reset_mask": np.array([True, False, False])})
        np.testing.assert_array_equal(info["_time"], [True, False, False])
        np.testing.assert_array_equal(obs["step"][:, 0], 0)  # all three restarted ...
        obs, _, terminated, truncated, info = venv.step(np.zeros((3, 2)))
        np.testing.assert_array_equal(truncated, [False, True, True])  # ... two without asking
        lost = info["final_info"]["episode_lost"]
        assert lost[0] == "" and "worker" in lost[1] and "worker" in lost[2]
        for _ in range(6):  # and the batch carries on
            venv.step(np.zeros((3, 2)))
        venv.close()


def test_a_partial_reset_after_a_server_restart_resets_the_whole_remade_group():
    with Server(workers=1) as first:
        endpoint = first.endpoint
        venv = gym.make_vec("barn_gym/Compensation-v0", num_envs=2, address=endpoint, timeout=2,
                            world_set=SMALL_WORLDS)
        venv.reset(seed=1)
        first.stop(signal.SIGKILL)
        with pytest.raises(barn_gym.ServerTimeout):
            venv.step(np.zeros((2, 2)))
    with Server(workers=1, bind=endpoint):
        venv.reset(options={"reset_mask": np.array([True, False])})
        _, _, _, truncated, info = venv.step(np.zeros((2, 2)))
        np.testing.assert_array_equal(truncated, [False, True])
        assert "no reply from" in info["final_info"]["episode_lost"][1]
        for _ in range(6):
            venv.step(np.zeros((2, 2)))
        venv.close()


def test_one_dead_server_of_two_costs_only_its_envs_episodes_and_returns():
    with Server(workers=1) as a, Server(workers=1) as b:
        endpoint_a = a.endpoint
        venv = gym.make_vec("barn_gym/Compensation-v0", num_envs=2, address=[endpoint_a, b.endpoint],
                            timeout=2, world_set=SMALL_WORLDS)
        venv.reset(seed=1)
        for _ in range(2):
            venv.step(np.zeros((2, 2)))
        a.stop(signal.SIGKILL)
        # No exception: a's env ends truncated with the reason, b's steps on (step 3 of 5).
        _, _, _, truncated, info = venv.step(np.zeros((2, 2)))
        assert truncated.tolist() == [True, False]
        assert "is not answering" in info["final_info"]["episode_lost"][0]
        _, _, _, truncated, info = venv.step(np.zeros((2, 2)))  # still down: lost again
        assert truncated[0] and "retries it" in info["final_info"]["episode_lost"][0]
        with Server(workers=1, bind=endpoint_a):
            group = venv.unwrapped._group
            deadline = time.monotonic() + 20
            while group.parts[0].down and time.monotonic() < deadline:
                time.sleep(0.2)
                venv.step(np.zeros((2, 2)))
            assert not group.parts[0].down, "a probe finds the restarted server"
            venv.reset(seed=2)
            # From here on both envs run 5-step episodes again: only the 5th step truncates.
            ends = []
            for _ in range(6):
                _, _, _, truncated, info = venv.step(np.zeros((2, 2)))
                ends.append(truncated.tolist())
                if "final_info" in info:
                    assert list(info["final_info"]["episode_lost"]) == ["", ""]
            assert ends == [[False, False]] * 4 + [[True, True], [False, False]]
            venv.close()


def test_when_every_server_of_a_batch_is_gone_the_request_raises():
    with Server(workers=1) as a, Server(workers=1) as b:
        venv = gym.make_vec("barn_gym/Compensation-v0", num_envs=2, address=[a.endpoint, b.endpoint],
                            timeout=2, world_set=SMALL_WORLDS)
        venv.reset(seed=1)
        a.stop(signal.SIGKILL)
        b.stop(signal.SIGKILL)
        with pytest.raises(barn_gym.ServerTimeout):
            venv.step(np.zeros((2, 2)))
        venv.close()


def test_the_reset_after_a_lost_episode_has_no_stale_reason():
    with Server(workers=1) as server:
        env = gym.make("barn_gym/Tuning-v0", address=server.endpoint, world_set=SMALL_WORLDS)
        env.reset(seed=0)
        _kill_worker(env)
        _, _, _, truncated, info = env.step(np.zeros(4))
        assert truncated and "worker" in info["episode_lost"]
        _, info = env.reset(seed=0)
        assert "episode_lost" not in info
        _, _, _, truncated, info = env.step(np.zeros(4))
        assert not truncated and "episode_lost" not in info
        env.close()
