"""The native vector env: Gymnasium's make_vec, both autoreset modes, the same results as
Gymnasium's own SyncVectorEnv over the single envs."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode, SyncVectorEnv

import praxis


def make_native(env_id="praxis/PointReach-v0", n=4, mode=AutoresetMode.NEXT_STEP, **kw):
    return gym.make_vec(
        env_id,
        num_envs=n,
        vectorization_mode="vector_entry_point",
        vector_kwargs=None,
        autoreset_mode=mode,
        **kw,
    )


def test_make_vec_returns_the_native_vector_env():
    envs = make_native("praxis/PandaReach-v0", n=16)
    assert isinstance(envs, praxis.PraxisVectorEnv)
    assert isinstance(envs, gym.vector.VectorEnv)
    assert envs.num_envs == 16
    assert envs.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
    assert envs.observation_space.shape == (16, 9)
    assert envs.single_action_space.shape == (3,)
    obs, infos = envs.reset(seed=0)
    assert obs.shape == (16, 9) and obs.dtype == np.float64
    obs, rew, te, tr, infos = envs.step(envs.action_space.sample())
    assert rew.shape == (16,) and te.dtype == np.bool_ and tr.dtype == np.bool_
    assert infos["distance"].shape == (16,) and infos["_distance"].all()
    assert infos["is_success"].dtype == np.bool_
    envs.close()
    envs.close()


def test_arrays_are_fresh_by_default_and_reused_with_copy_false():
    # As Gymnasium's vector envs (copy=True): what a caller keeps is never overwritten.
    envs = make_native(n=3)
    obs0, _ = envs.reset(seed=0)
    kept = obs0.copy()
    obs1, r1, *_ = envs.step(np.ones((3, 2)))
    obs2, r2, *_ = envs.step(np.ones((3, 2)))
    assert obs0 is not obs1 and obs1 is not obs2 and r1 is not r2
    np.testing.assert_array_equal(obs0, kept)
    assert not np.array_equal(obs1, obs2)
    reusing = praxis.PraxisVectorEnv("PointReach-v0", num_envs=3, copy=False)
    a, _ = reusing.reset(seed=0)
    b, r, *_ = reusing.step(np.ones((3, 2)))
    c, s, *_ = reusing.step(np.ones((3, 2)))
    assert a is b is c and r is s


def run_pair(native, reference, steps, seed=3):
    rng = np.random.default_rng(seed)
    no, ni = native.reset(seed=seed)
    ro, ri = reference.reset(seed=seed)
    np.testing.assert_array_equal(no, ro)
    ended = 0
    for _ in range(steps):
        a = rng.uniform(-1, 1, size=native.action_space.shape)
        n_out = native.step(a)
        r_out = reference.step(a)
        for x, y in zip(n_out[:4], r_out[:4]):
            np.testing.assert_array_equal(x, y)
        yield n_out, r_out
        ended += int(np.logical_or(n_out[2], n_out[3]).sum())
    assert ended > 0, "no episode ended: the test would not check autoreset"


def assert_same_infos(native, reference, where=""):
    """The same keys (no extras on either side), masks and values, nested infos included."""
    assert sorted(native) == sorted(reference), where
    for key, value in reference.items():
        if isinstance(value, dict):
            assert_same_infos(native[key], value, f"{where}[{key!r}]")
        elif key == "final_obs":
            mask = reference["_final_obs"]
            for i in np.flatnonzero(mask):
                np.testing.assert_array_equal(native[key][i], value[i], err_msg=f"{where}{key}[{i}]")
        else:
            assert native[key].dtype == value.dtype, f"{where}{key}: {native[key].dtype} vs {value.dtype}"
            np.testing.assert_array_equal(native[key], value, err_msg=f"{where}{key}")


@pytest.mark.parametrize("env_id", ["praxis/PointReach-v0", "praxis/PandaReach-v0"])
@pytest.mark.parametrize("mode", [AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP])
def test_same_results_and_infos_as_gymnasium_sync_vector_env(mode, env_id):
    # Over episode boundaries in both autoreset modes: the native env's info is
    # SyncVectorEnv's exactly (no "autoreset" or "TimeLimit.truncated" keys of its own).
    n = 4
    native = make_native(env_id, n=n, mode=mode, max_episode_steps=20)
    reference = SyncVectorEnv(
        [lambda: gym.make(env_id, max_episode_steps=20) for _ in range(n)],
        autoreset_mode=mode,
    )
    assert sorted(native.reset(seed=1)[1]) == sorted(reference.reset(seed=1)[1])
    boundaries = 0
    for t, ((_, _, te, tr, ninfo), (_, _, _, _, rinfo)) in enumerate(run_pair(native, reference, 70)):
        assert_same_infos(ninfo, rinfo, f"step {t}: ")
        assert "autoreset" not in ninfo and "TimeLimit.truncated" not in ninfo
        if (te | tr).any():
            boundaries += 1
            if mode == AutoresetMode.SAME_STEP:
                assert "final_info" in ninfo and ninfo["_final_obs"].tolist() == (te | tr).tolist()
        else:
            assert "final_obs" not in ninfo
    assert boundaries >= 3


def test_next_step_autoreset_contract():
    envs = make_native("praxis/PointReach-v0", n=2, max_episode_steps=3)
    envs.reset(seed=0)
    for _ in range(3):
        obs, rew, te, tr, _ = envs.step(np.zeros((2, 2)))
    assert tr.all()
    last = obs.copy()
    obs, rew, te, tr, infos = envs.step(np.ones((2, 2)))  # ignored: the envs reset
    assert (rew == 0).all() and not te.any() and not tr.any()
    assert not np.array_equal(obs, last)


def test_same_step_autoreset_contract():
    envs = make_native("praxis/PointReach-v0", n=2, mode=AutoresetMode.SAME_STEP, max_episode_steps=3)
    assert envs.metadata["autoreset_mode"] == AutoresetMode.SAME_STEP
    envs.reset(seed=0)
    for _ in range(3):
        obs, rew, te, tr, infos = envs.step(np.zeros((2, 2)))
    assert tr.all()
    assert infos["_final_obs"].all() and infos["_final_info"].all()
    assert infos["final_obs"][0].shape == (4,)
    assert not np.array_equal(infos["final_obs"][0], obs[0])  # obs is the next episode's
    assert (rew != 0).all()


def test_seeds_per_env_and_thread_independence():
    a = praxis.PraxisVectorEnv("PandaTargetEnv-v0", num_envs=3)
    b = praxis.PraxisVectorEnv("PandaTargetEnv-v0", num_envs=3)
    oa, _ = a.reset(seed=[5, 6, 7])
    ob, _ = b.reset(seed=5)
    np.testing.assert_array_equal(oa, ob)
    single = gym.make("praxis/PandaTargetEnv-v0")
    np.testing.assert_array_equal(single.reset(seed=6)[0], oa[1])
    with pytest.raises(ValueError, match="seeds"):
        a.reset(seed=[1, 2])


def test_own_threads_give_the_same_steps_and_bad_counts_are_refused():
    runs = []
    for threads in [None, 1, 3]:
        envs = praxis.PraxisVectorEnv("PandaPush-v3", num_envs=4, threads=threads)
        if threads is not None:
            assert envs._env.threads == threads
        obs, _ = envs.reset(seed=2)
        rng = np.random.default_rng(0)
        seen = [obs["observation"].copy()]
        for _ in range(5):
            obs, *_ = envs.step(rng.uniform(-1, 1, (4, 3)).astype(np.float32))
            seen.append(obs["observation"].copy())
        runs.append(np.stack(seen))
    np.testing.assert_array_equal(runs[0], runs[1])
    np.testing.assert_array_equal(runs[0], runs[2])
    for bad in [0, -2, 1.5, "2", True]:
        with pytest.raises(ValueError, match="threads"):
            praxis.PraxisVectorEnv("PointReach-v0", num_envs=2, threads=bad)
    # The native layer refuses a pool of no threads itself, as a ValueError.
    with pytest.raises(ValueError, match="threads must be at least 1"):
        praxis._praxis.VectorEnv("PointReach-v0", {}, 2, False, 0)


def test_every_schedule_gives_the_same_steps_and_bad_ones_are_refused():
    runs = []
    for schedule in ["adaptive", "parallel", "serial"]:
        envs = praxis.PraxisVectorEnv("PointReach-v0", num_envs=3, threads=2, schedule=schedule)
        assert envs._env.schedule == schedule
        obs, _ = envs.reset(seed=4)
        rng = np.random.default_rng(1)
        seen = [obs.copy()]
        # Enough steps for the adaptive schedule to measure both ways and retry one.
        for _ in range(70):
            obs, reward, *_ = envs.step(rng.uniform(-1, 1, (3, 2)))
            seen.append(np.concatenate([obs.ravel(), reward]))
        runs.append(np.concatenate([s.ravel() for s in seen]))
    np.testing.assert_array_equal(runs[0], runs[1])
    np.testing.assert_array_equal(runs[0], runs[2])
    assert praxis.PraxisVectorEnv("PointReach-v0", num_envs=2)._env.schedule == "adaptive"
    for bad in ["fast", "", 3, None]:
        with pytest.raises(ValueError, match="schedule"):
            praxis.PraxisVectorEnv("PointReach-v0", num_envs=2, schedule=bad)
    # The native layer refuses an unknown name itself, as a ValueError.
    with pytest.raises(ValueError, match="schedule must be"):
        praxis._praxis.VectorEnv("PointReach-v0", {}, 2, False, None, "fast")


def test_bad_arguments():
    with pytest.raises(ValueError, match="num_envs"):
        praxis.PraxisVectorEnv("PointReach-v0", num_envs=0)
    with pytest.raises(ValueError, match="bogus"):
        praxis.PraxisVectorEnv("PointReach-v0", num_envs=2, bogus=1)
    envs = praxis.PraxisVectorEnv("PointReach-v0", num_envs=2)
    envs.reset(seed=0)
    with pytest.raises(ValueError, match="shape"):
        envs.step(np.zeros((3, 2)))
    with pytest.raises(ValueError, match="not finite"):
        envs.step(np.full((2, 2), np.nan))


@pytest.mark.parametrize("shape", [(12,), (1, 12), (12, 1), (3, 4), (4, 3, 1)])
def test_actions_of_another_shape_are_refused_not_flattened(shape):
    envs = praxis.PraxisVectorEnv("PandaReach-v0", num_envs=4)
    envs.reset(seed=0)
    with pytest.raises(ValueError, match=r"expected \(4, 3\)"):
        envs.step(np.zeros(shape))
    envs.step(np.zeros((4, 3)))


def test_a_closed_vector_env_raises_as_the_single_env_does():
    envs = praxis.PraxisVectorEnv("PointReach-v0", num_envs=2)
    envs.reset(seed=0)
    envs.close()
    with pytest.raises(praxis.PraxisError, match="closed"):
        envs.step(np.zeros((2, 2)))
    with pytest.raises(praxis.PraxisError, match="closed"):
        envs.reset(seed=0)
    envs.close()
    single = gym.make("praxis/PointReach-v0")
    single.reset(seed=0)
    single.close()
    with pytest.raises(praxis.PraxisError, match="closed"):
        single.step(np.zeros(2))


def test_a_directly_built_vector_env_has_the_registry_time_limit():
    from praxis import PraxisVectorEnv

    venv = PraxisVectorEnv("PointReach-v0", num_envs=2)
    venv.reset(seed=0)
    still = np.zeros((2,) + venv.single_action_space.shape)
    for t in range(1, 51):
        _, _, terminated, truncated, _ = venv.step(still)
        assert not terminated.any()
        # PointReach-v0 is registered with 50 steps: standing still, both are cut there.
        assert truncated.all() == (t == 50), t


def test_rgb_array_frames_are_sync_vector_envs():
    native = make_native("praxis/PandaReach-v0", n=2, render_mode="rgb_array")
    reference = SyncVectorEnv([lambda: gym.make("praxis/PandaReach-v0", render_mode="rgb_array") for _ in range(2)])
    assert native.render_mode == "rgb_array" and "rgb_array" in native.metadata["render_modes"]
    native.reset(seed=2)
    reference.reset(seed=2)
    a = np.full((2, 3), 0.5)
    native.step(a)
    reference.step(a)
    frames, expected = native.render(), reference.render()
    assert len(frames) == 2 and frames[0].dtype == np.uint8 and frames[0].ndim == 3
    for f, g in zip(frames, expected):
        np.testing.assert_array_equal(f, g)
    assert not np.array_equal(frames[0], frames[1]), "two seeds, two targets"
    assert make_native(n=2).render() == (None, None)
    with pytest.raises(ValueError, match="render_mode='human'"):
        make_native("praxis/PandaReach-v0", n=2, render_mode="human")
