"""barn_gym.pipeline.learner: n-step sampling, staging while a round trains, the noise
schedule, and an overlapped TD3 run that is the same for a seed whatever the threads do."""

import gymnasium as gym
import numpy as np
import pytest
import torch
from stable_baselines3.common.vec_env import DummyVecEnv

from barn_gym.pipeline.learner import OverlappedTD3, ScheduledNoise, StagedReplayBuffer


def buffer_with(rewards, dones, timeouts=None, n_steps=3, gamma=0.5, size=16):
    """One env's transitions: observation t is [t], next observation [t + 1]."""
    buffer = StagedReplayBuffer(size, gym.spaces.Box(-1e9, 1e9, (1,)), gym.spaces.Box(-1, 1, (1,)),
                                n_envs=1, n_steps=n_steps, gamma=gamma)
    timeouts = timeouts or [False] * len(rewards)
    for t, (r, d, cut) in enumerate(zip(rewards, dones, timeouts, strict=True)):
        buffer.add(np.array([[t]], np.float32), np.array([[t + 1]], np.float32), np.zeros((1, 1)),
                   np.array([r]), np.array([d]), [{"TimeLimit.truncated": cut}])
    return buffer


def samples(buffer, rows):
    data = buffer._n_step_samples(np.asarray(rows), np.zeros(len(rows), int), None)
    return (data.rewards.numpy().ravel(), data.next_observations.numpy().ravel(), data.dones.numpy().ravel(),
            data.discounts.numpy().ravel())


def test_n_step_returns_stop_at_episode_ends_and_at_the_newest_transition():
    # Episode A: t = 0..3, terminated at 3; episode B: t = 4..6, truncated at 6; then 7, 8 open.
    rewards = [1, 2, 4, 8, 16, 32, 64, 128, 256]
    dones = [0, 0, 0, 1, 0, 0, 1, 0, 0]
    timeouts = [False] * 6 + [True, False, False]
    buffer = buffer_with(rewards, dones, timeouts)
    returns, next_obs, done, discount = samples(buffer, [0, 2, 3, 4, 5, 7, 8])
    # From 0: 1 + 0.5 * 2 + 0.25 * 4, bootstrapped from observation 3 with 0.5^3.
    assert returns[0] == pytest.approx(3.0) and next_obs[0] == 3 and done[0] == 0 and discount[0] == 0.125
    # From 2: 4 + 0.5 * 8, and the episode's end (terminated: no bootstrap).
    assert returns[1] == pytest.approx(8.0) and next_obs[1] == 4 and done[1] == 1 and discount[1] == 0.25
    assert returns[2] == pytest.approx(8.0) and done[2] == 1
    # From 4: 16 + 16 + 16, truncated at 6: bootstrapped from its next observation, 7.
    assert returns[3] == pytest.approx(48.0) and next_obs[3] == 7 and done[3] == 0 and discount[3] == 0.125
    assert returns[4] == pytest.approx(64.0) and next_obs[4] == 7 and discount[4] == 0.25
    # From 7: only 7 and 8 are stored; the sum stops at the newest.
    assert returns[5] == pytest.approx(128 + 128) and next_obs[5] == 9 and discount[5] == 0.25
    assert returns[6] == pytest.approx(256) and discount[6] == 0.5


def test_one_step_sampling_is_plain_td3():
    buffer = buffer_with([1, 2, 3], [0, 0, 1], n_steps=1, gamma=0.9)
    returns, next_obs, done, discount = samples(buffer, [0, 1, 2])
    assert returns.tolist() == [1, 2, 3] and next_obs.tolist() == [1, 2, 3]
    assert done.tolist() == [0, 0, 1] and discount == pytest.approx([0.9, 0.9, 0.9])


def test_the_sum_never_runs_past_the_write_position_of_a_full_buffer():
    # 6 transitions into 4 slots: slots hold t = 4, 5, 2, 3; the newest is t = 5 (slot 1).
    buffer = buffer_with([1, 2, 4, 8, 16, 32], [0] * 6, size=4)
    returns, next_obs, _, discount = samples(buffer, [0, 1, 2])
    assert returns[0] == pytest.approx(16 + 16) and next_obs[0] == 6 and discount[0] == 0.25  # 4, 5
    assert returns[1] == pytest.approx(32) and discount[1] == 0.5                             # 5 only
    assert returns[2] == pytest.approx(4 + 4 + 4) and next_obs[2] == 5                        # 2, 3, 4


def test_cut_episodes_ends_every_env_at_its_newest_transition():
    buffer = buffer_with([1, 2, 4], [0, 0, 0])
    buffer.cut_episodes()
    buffer.add(np.array([[10]], np.float32), np.array([[11]], np.float32), np.zeros((1, 1)), np.array([100.0]),
               np.array([0]), [{}])  # a new episode after a resume
    returns, next_obs, done, discount = samples(buffer, [1])
    assert returns[0] == pytest.approx(2 + 2) and next_obs[0] == 3 and done[0] == 0 and discount[0] == 0.25


def test_a_frozen_buffer_stages_what_is_added_until_it_thaws():
    buffer = buffer_with([1, 2], [0, 0])
    buffer.freeze()
    obs = np.array([[7]], np.float32)
    buffer.add(obs, obs + 1, np.zeros((1, 1)), np.array([5.0]), np.array([0]), [{}])
    obs[0, 0] = -1  # the caller's arrays may be reused: the staged copy keeps the value
    assert buffer.size() == 2 and len(buffer.staged) == 1
    buffer.thaw()
    assert buffer.size() == 3 and not buffer.staged and buffer.observations[2, 0, 0] == 7


def test_the_noise_decays_linearly_and_differs_between_envs():
    noise = ScheduledNoise(0.2, 0.05, width=2, n_envs=3, seed=1)
    assert noise.sigma == pytest.approx(0.2)
    noise.progress = 0.5
    assert noise.sigma == pytest.approx(0.125)
    noise.progress = 2.0
    assert noise.sigma == pytest.approx(0.05)
    draws = noise()
    assert draws.shape == (3, 2) and len({tuple(row) for row in draws}) == 3


def test_held_noise_keeps_each_envs_draw_until_its_hold_or_its_episode_ends():
    noise = ScheduledNoise(0.2, 0.2, width=2, n_envs=2, seed=4, hold=3)
    first = noise()
    assert np.array_equal(noise(), first) and np.array_equal(noise(), first)
    fourth = noise()  # both envs' draws were held for 3 steps
    assert not np.any(fourth == first)
    noise.reset([1])  # env 1's episode ended: it draws afresh, env 0 holds on
    fifth = noise()
    assert np.array_equal(fifth[0], fourth[0]) and not np.any(fifth[1] == fourth[1])
    noise.progress, noise.final = 1.0, 0.1  # held draws follow the std of the moment
    np.testing.assert_allclose(noise(), fifth / 2)
    restored = ScheduledNoise(0.2, 0.1, width=2, n_envs=2, seed=99, hold=3)
    restored.set_state(noise.state())
    restored.progress = 1.0
    assert np.array_equal(restored(), noise())


def test_noise_held_for_one_step_is_the_plain_schedule():
    plain = np.random.default_rng(8).normal(0.0, 0.2, size=(3, 2))
    assert np.array_equal(ScheduledNoise(0.2, 0.05, width=2, n_envs=3, seed=8, hold=1)(), plain)
    with pytest.raises(ValueError, match="hold"):
        ScheduledNoise(0.2, 0.05, width=2, n_envs=3, seed=8, hold=0)


def train(overlap, seed=3):
    torch.manual_seed(seed)
    env = DummyVecEnv([lambda: gym.make("Pendulum-v1") for _ in range(2)])
    noise = ScheduledNoise(0.2, 0.05, width=1, n_envs=2, seed=seed)
    model = OverlappedTD3("MlpPolicy", env, learning_starts=64, batch_size=32, train_freq=(1, "step"),
                          gradient_steps=4, action_noise=noise, replay_buffer_class=StagedReplayBuffer,
                          replay_buffer_kwargs={"n_steps": 3, "gamma": 0.99, "seed": seed},
                          policy_kwargs={"net_arch": [16, 16]}, overlap=overlap, seed=seed, device="cpu")
    rounds = []
    model.on_round = lambda m: rounds.append(m.num_timesteps)
    model.learn(400)
    return model, rounds


def test_an_overlapped_run_is_the_same_for_a_seed_and_trains():
    a, rounds = train(overlap=True)
    b, _ = train(overlap=True)
    assert a._n_updates == b._n_updates == 4 * len(rounds) > 100
    for p, q in zip(a.actor.parameters(), b.actor.parameters(), strict=True):
        assert torch.equal(p, q)
    assert a.replay_buffer.size() * 2 == a.num_timesteps == 400
    # The acting copy follows the learner: after the run it holds the final weights.
    for p, q in zip(a.actor.parameters(), a._behaviour.parameters(), strict=True):
        assert torch.equal(p, q)
    # Not overlapping, the same schedule with the acting copy one round fresher.
    c, _ = train(overlap=False)
    assert c._n_updates == a._n_updates
    assert not all(torch.equal(p, q) for p, q in zip(a.actor.parameters(), c.actor.parameters(), strict=True))


def test_learning_leaves_nothing_in_the_temp_dir(tmp_path, monkeypatch):
    # SB3 without a logger of its own makes an empty SB3-<date> folder there at every learn().
    import tempfile
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    monkeypatch.delenv("SB3_LOGDIR", raising=False)
    env = DummyVecEnv([lambda: gym.make("Pendulum-v1")])
    model = OverlappedTD3("MlpPolicy", env, learning_starts=8, batch_size=4, replay_buffer_class=StagedReplayBuffer,
                          policy_kwargs={"net_arch": [8]}, seed=1, device="cpu")
    model.learn(16)
    model.learn(8, reset_num_timesteps=False)
    assert model._n_updates > 0
    assert list(tmp_path.iterdir()) == []


def test_the_actor_waits_for_actor_starts_gradient_steps():
    env = DummyVecEnv([lambda: gym.make("Pendulum-v1")])
    model = OverlappedTD3("MlpPolicy", env, learning_starts=32, batch_size=16, train_freq=(1, "step"),
                          gradient_steps=4, replay_buffer_class=StagedReplayBuffer, actor_starts=40,
                          policy_kwargs={"net_arch": [8]}, seed=1, device="cpu")
    start = [p.clone() for p in model.actor.parameters()]
    critic_start = [p.clone() for p in model.critic.parameters()]
    model.learn(32 + 10)  # 10 rounds of 4: the first 40 gradient steps
    assert model._n_updates == 40
    assert all(torch.equal(p, q) for p, q in zip(model.actor.parameters(), start, strict=True))
    assert not all(torch.equal(p, q) for p, q in zip(model.critic.parameters(), critic_start, strict=True))
    assert all(p.requires_grad for p in model.actor.parameters())
    model.learn(8, reset_num_timesteps=False)
    assert not all(torch.equal(p, q) for p, q in zip(model.actor.parameters(), start, strict=True))


def test_the_n_step_sums_are_sb3s():
    """SB3 (>= 2.7) has an n-step buffer of its own (NStepReplayBuffer) with the same sums; the
    pipeline keeps its own for the generator it samples with (SB3's draws from NumPy's global
    one, which the learner's thread would share with the rest of the process) and for the
    staging while a round trains. The two agree on every transition of a buffer with
    terminations, truncations and its newest transition."""
    from stable_baselines3.common.buffers import NStepReplayBuffer

    rewards = [1, 2, 4, 8, 16, 32, 64, 128, 256, 3]
    dones = [0, 0, 0, 1, 0, 0, 1, 0, 0, 0]
    timeouts = [False] * 6 + [True, False, False, False]
    ours = buffer_with(rewards, dones, timeouts, n_steps=4, gamma=0.9)
    theirs = NStepReplayBuffer(16, gym.spaces.Box(-1e9, 1e9, (1,)), gym.spaces.Box(-1, 1, (1,)), n_envs=1,
                               n_steps=4, gamma=0.9)
    for t, (r, d, cut) in enumerate(zip(rewards, dones, timeouts, strict=True)):
        theirs.add(np.array([[t]], np.float32), np.array([[t + 1]], np.float32), np.zeros((1, 1)),
                   np.array([r]), np.array([d]), [{"TimeLimit.truncated": cut}])
    rows = np.arange(len(rewards))
    a = ours._n_step_samples(rows, np.zeros(len(rows), int), None)
    b = theirs._get_samples(rows)
    for field in ("rewards", "next_observations", "dones", "discounts"):
        assert getattr(a, field).numpy() == pytest.approx(getattr(b, field).numpy(), rel=1e-6), field
