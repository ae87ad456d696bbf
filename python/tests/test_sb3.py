"""Stable-Baselines3's own checker and the SB3 VecEnv adapter. SB3 (and torch) are not
test dependencies of praxis: these run where SB3 is installed, as in
scripts/bench_python.sh's virtualenv, and are skipped elsewhere."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

sb3 = pytest.importorskip("stable_baselines3")

from stable_baselines3.common.env_checker import check_env  # noqa: E402

import praxis  # noqa: E402
import praxis.sb3  # noqa: E402


@pytest.mark.parametrize("gid", praxis.env_ids())
def test_sb3_check_env_passes(gid):
    kwargs = {"normalize_action": True} if "PandaEnv" in gid or "PandaTargetEnv" in gid else {}
    check_env(gym.make(gid, **kwargs).unwrapped, warn=True)


def test_vec_env_contract():
    venv = praxis.sb3.PraxisVecEnv("praxis/PointReach-v0", n_envs=3, max_episode_steps=4)
    assert isinstance(venv, sb3.common.vec_env.VecEnv)
    venv.seed(0)
    obs = venv.reset()
    assert obs.shape == (3, 4)
    for _ in range(4):
        venv.step_async(np.zeros((3, 2)))
        obs, rewards, dones, infos = venv.step_wait()
    assert dones.all() and len(infos) == 3
    for info in infos:
        assert info["TimeLimit.truncated"] is True
        assert info["terminal_observation"].shape == (4,)
        assert "is_success" in info
    assert not np.array_equal(infos[0]["terminal_observation"], obs[0])
    assert venv.env_is_wrapped(gym.Wrapper) == [False] * 3
    assert venv.get_attr("render_mode") == [None] * 3


def test_vec_env_threads_option():
    venv = praxis.sb3.PraxisVecEnv("PointReach-v0", n_envs=2, threads=1)
    assert venv._venv.threads == 1
    venv.reset()
    with pytest.raises(ValueError, match="threads"):
        praxis.sb3.PraxisVecEnv("PointReach-v0", n_envs=2, threads=0)
    assert praxis.sb3.PraxisVecEnv("PointReach-v0", n_envs=2)._venv.schedule == "adaptive"
    assert praxis.sb3.make_vec_env("PointReach-v0", n_envs=2, schedule="serial").venv._venv.schedule == "serial"
    with pytest.raises(ValueError, match="schedule"):
        praxis.sb3.PraxisVecEnv("PointReach-v0", n_envs=2, schedule="threads")


def test_same_transitions_as_sb3_dummy_vec_env():
    from stable_baselines3.common.vec_env import DummyVecEnv

    n = 2
    native = praxis.sb3.PraxisVecEnv("PointReach-v0", n_envs=n, max_episode_steps=7)
    dummy = DummyVecEnv([lambda: gym.make("praxis/PointReach-v0", max_episode_steps=7) for _ in range(n)])
    native.seed(5)
    dummy.seed(5)
    np.testing.assert_array_equal(native.reset(), dummy.reset())
    rng = np.random.default_rng(0)
    for _ in range(30):
        a = rng.uniform(-1, 1, size=(n, 2))
        o1, r1, d1, i1 = native.step(a)
        o2, r2, d2, i2 = dummy.step(a)
        np.testing.assert_array_equal(o1, o2)
        np.testing.assert_allclose(r1, r2)
        np.testing.assert_array_equal(d1, d2)
        for x, y in zip(i1, i2):
            assert x["TimeLimit.truncated"] == y["TimeLimit.truncated"]
            if "terminal_observation" in y:
                np.testing.assert_array_equal(x["terminal_observation"], y["terminal_observation"])


def test_ppo_trains_on_the_adapter():
    from stable_baselines3 import PPO

    venv = praxis.sb3.make_vec_env("PointReach-v0", n_envs=2, seed=0)
    model = PPO("MlpPolicy", venv, n_steps=64, batch_size=32, n_epochs=1, seed=0, device="cpu")
    model.learn(512)
    assert len(model.ep_info_buffer) > 0
    assert len(model.ep_success_buffer) > 0


def test_goal_env_adapter_gives_dict_observations_and_her_rewards():
    venv = praxis.sb3.PraxisVecEnv("PandaPush-v3", n_envs=2, max_episode_steps=3)
    assert isinstance(venv.observation_space, gym.spaces.Dict)
    venv.seed(0)
    obs = venv.reset()
    assert obs["observation"].shape == (2, 18) and obs["observation"].dtype == np.float32
    for _ in range(3):
        venv.step_async(np.zeros((2, 3)))
        obs, rewards, dones, infos = venv.step_wait()
    assert dones.all()
    assert set(infos[0]["terminal_observation"]) == {"observation", "achieved_goal", "desired_goal"}
    # What HerReplayBuffer calls: one reward per relabelled transition.
    rewards = venv.env_method("compute_reward", obs["achieved_goal"], obs["desired_goal"], infos, indices=[0])[0]
    assert rewards.shape == (2,) and rewards.dtype == np.float32


def test_sac_with_her_trains_on_a_goal_env():
    from stable_baselines3 import SAC, HerReplayBuffer

    venv = praxis.sb3.make_vec_env("PandaReach-v3", n_envs=1, seed=0)
    model = SAC(
        "MultiInputPolicy",
        venv,
        replay_buffer_class=HerReplayBuffer,
        replay_buffer_kwargs={"n_sampled_goal": 4, "goal_selection_strategy": "future"},
        learning_starts=100,
        batch_size=32,
        seed=0,
        device="cpu",
    )
    model.learn(300)
    assert model.replay_buffer.size() > 0


def test_vec_video_recorder_records_the_praxis_vec_env(tmp_path):
    # SB3's own recorder on the adapter: it needs render_mode "rgb_array", the frame rate
    # and the tiled frames of get_images().
    pytest.importorskip("moviepy")
    from stable_baselines3.common.vec_env import VecVideoRecorder

    venv = praxis.sb3.make_vec_env("PandaReach-v0", n_envs=2, seed=0, render_mode="rgb_array")
    assert venv.render_mode == "rgb_array"
    frames = venv.get_images()
    assert len(frames) == 2 and frames[0].dtype == np.uint8
    recorder = VecVideoRecorder(
        venv, str(tmp_path), record_video_trigger=lambda step: step == 0, video_length=10, name_prefix="reach"
    )
    recorder.reset()
    for _ in range(12):
        recorder.step(np.zeros((2, 3)))
    recorder.close()
    videos = list(tmp_path.glob("reach*.mp4"))
    assert len(videos) == 1 and videos[0].stat().st_size > 1000
    from stable_baselines3.common.vec_env.base_vec_env import tile_images

    tiled = praxis.sb3.make_vec_env("PandaReach-v0", n_envs=2, seed=1, render_mode="rgb_array")
    tiled.reset()
    np.testing.assert_array_equal(tiled.render(), tile_images(tiled.get_images()))
    with pytest.raises(ValueError, match="render_mode"):
        praxis.sb3.make_vec_env("PandaReach-v0", render_mode="human")


def test_the_sb3_adapter_pickles_mid_episode():
    import pickle

    venv = praxis.sb3.PraxisVecEnv("PandaPush-v3", n_envs=2)
    venv.seed(3)
    venv.reset()
    for _ in range(5):
        venv.step(np.full((2, 3), 0.2))
    twin = pickle.loads(pickle.dumps(venv))
    rng = np.random.default_rng(0)
    for _ in range(60):  # past the 50-step limit: autoreset on both
        a = rng.uniform(-1, 1, (2, 3))
        (o1, r1, d1, _), (o2, r2, d2, _) = venv.step(a), twin.step(a)
        for k in o1:
            np.testing.assert_array_equal(o1[k], o2[k])
        np.testing.assert_array_equal(r1, r2)
        np.testing.assert_array_equal(d1, d2)
