"""Pickling and deep-copying envs: a copy continues exactly where the original is."""

from __future__ import annotations

import copy
import pickle

import gymnasium as gym
import numpy as np
import pytest

import praxis


def same(a, b, where):
    if isinstance(a, dict):
        assert sorted(a) == sorted(b), where
        for k in a:
            same(a[k], b[k], f"{where}[{k!r}]")
    elif isinstance(a, np.ndarray) and a.dtype == object:
        assert len(a) == len(b), where
        for i, (u, v) in enumerate(zip(a, b)):
            assert (u is None) == (v is None), f"{where}[{i}]"
            if u is not None:
                same(u, v, f"{where}[{i}]")
    else:
        np.testing.assert_array_equal(np.asarray(a), np.asarray(b), err_msg=where)


def run_both(original, twin, actions):
    for t, a in enumerate(actions):
        x, y = original.step(a), twin.step(a)
        for i, (u, v) in enumerate(zip(x, y)):
            same(u, v, f"step {t}, item {i}")
        if x[2] or x[3]:
            same(original.reset()[0], twin.reset()[0], f"reset after step {t}")


def advance(env, steps):
    for _ in range(steps):
        _, _, terminated, truncated, _ = env.step(env.action_space.sample())
        if terminated or truncated:
            env.reset()


@pytest.mark.parametrize("gid", praxis.env_ids())
@pytest.mark.parametrize("how", ["pickle", "deepcopy"])
def test_a_copy_steps_identically_to_the_original(gid, how):
    env = gym.make(gid)
    env.action_space.seed(7)
    env.reset(seed=3)
    advance(env, 15)
    env.reset()  # an unseeded reset continues the stream: the copy must too
    advance(env, 5)
    twin = pickle.loads(pickle.dumps(env)) if how == "pickle" else copy.deepcopy(env)
    assert twin.spec.id == gid
    run_both(env, twin, [env.action_space.sample() for _ in range(100)])


def test_reset_options_travel_with_the_copy():
    env = gym.make("praxis/PandaPush-v3")
    env.reset(seed=1, options={"object": [0.05, -0.05, 0.02], "target": [-0.1, 0.1, 0.02]})
    env.step(np.array([0.5, 0.0, -0.5]))
    twin = pickle.loads(pickle.dumps(env))
    same(twin.unwrapped._env.step(np.zeros(3))[0], env.unwrapped._env.step(np.zeros(3))[0], "after options")


def test_a_fresh_and_a_closed_env_pickle():
    # The config travels: four frames a step, as the original was built.
    fresh = pickle.loads(pickle.dumps(gym.make("praxis/PandaReach-v0", frame_skip=4)))
    built = gym.make("praxis/PandaReach-v0", frame_skip=4)
    default = gym.make("praxis/PandaReach-v0")
    for e in (fresh, built, default):
        e.reset(seed=2)
    a = np.ones(3)
    after = fresh.step(a)[0]
    same(after, built.step(a)[0], "fresh")
    assert not np.array_equal(after, default.step(a)[0])
    closed = gym.make("praxis/PointReach-v0")
    closed.reset(seed=0)
    closed.close()
    again = pickle.loads(pickle.dumps(closed))
    with pytest.raises(praxis.PraxisError, match="closed"):
        again.step(np.zeros(2))


def test_a_log_past_its_limit_refuses_to_pickle_until_a_seeded_reset():
    env = gym.make("praxis/PointReach-v0")
    env.reset(seed=0)
    env.unwrapped._env._limit_log(10)
    for _ in range(6):
        env.step(np.zeros(2))  # 12 numbers > 10
    with pytest.raises(praxis.PraxisError, match=r"cannot be pickled.*reset\(seed="):
        pickle.dumps(env)
    env.reset(seed=1)
    env.step(np.ones(2))
    twin = pickle.loads(pickle.dumps(env))
    same(twin.step(np.ones(2))[0], env.step(np.ones(2))[0], "after the seeded reset")


@pytest.mark.parametrize("mode", [gym.vector.AutoresetMode.NEXT_STEP, gym.vector.AutoresetMode.SAME_STEP])
def test_the_vector_env_pickles_across_episode_boundaries(mode):
    envs = gym.make_vec(
        "praxis/PandaPush-v3",
        num_envs=3,
        vectorization_mode="vector_entry_point",
        autoreset_mode=mode,
        max_episode_steps=8,
    )
    envs.action_space.seed(0)
    envs.reset(seed=[4, 5, 6])
    for _ in range(12):
        envs.step(envs.action_space.sample())
    twin = pickle.loads(pickle.dumps(envs))
    assert twin.autoreset_mode == mode and twin.num_envs == 3
    for t in range(20):
        a = envs.action_space.sample()
        for i, (u, v) in enumerate(zip(envs.step(a), twin.step(a))):
            same(u, v, f"step {t}, item {i}")
    twin.close()
    envs.step(envs.action_space.sample())  # the original is its own env


def test_async_vector_env_in_spawned_processes_with_shared_memory():
    # Gymnasium's AsyncVectorEnv pickles what it sends to fresh (spawned) interpreters.
    envs = gym.make_vec(
        "praxis/PointReach-v0",
        num_envs=2,
        vectorization_mode="async",
        vector_kwargs={"context": "spawn", "shared_memory": True},
    )
    reference = gym.make_vec("praxis/PointReach-v0", num_envs=2, vectorization_mode="sync")
    try:
        same(envs.reset(seed=9)[0], reference.reset(seed=9)[0], "reset")
        a = np.full((2, 2), 0.3)
        same(envs.step(a)[0], reference.step(a)[0], "step")
    finally:
        envs.close()
