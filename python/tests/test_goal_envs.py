"""panda-gym's tasks in praxis's namespace as gymnasium-robotics' GoalEnv: Dict
observations of float32, compute_reward / compute_terminated over goal pairs (single and
batched, as Stable-Baselines3's HerReplayBuffer calls them), reset options, and the native
vector env's dict observations."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode, SyncVectorEnv

import praxis

GOAL_IDS = [g for g in praxis.env_ids() if g.endswith("-v3")]


def test_the_twenty_four_panda_gym_ids_are_registered():
    assert len(GOAL_IDS) == 24
    for task in ["Reach", "Push", "Slide", "PickAndPlace", "Stack", "Flip"]:
        for control in ["", "Joints"]:
            for reward in ["", "Dense"]:
                gid = f"praxis/Panda{task}{control}{reward}-v3"
                assert gid in GOAL_IDS
                assert gym.registry[gid].max_episode_steps == (100 if task == "Stack" else 50)


@pytest.mark.parametrize("gid", GOAL_IDS)
def test_dict_observations_and_rewards_of_goal_pairs(gid):
    env = gym.make(gid)
    space = env.observation_space
    assert isinstance(space, gym.spaces.Dict)
    assert sorted(space.spaces) == ["achieved_goal", "desired_goal", "observation"]
    assert all(s.dtype == np.float32 and s.low.min() == -10 and s.high.max() == 10 for s in space.spaces.values())
    obs, info = env.reset(seed=0)
    assert obs in space and "is_success" in info
    task = gid.split("Panda")[1].split("Joints")[0].split("Dense")[0].split("-")[0]
    n_obs, n_goal = {
        "Reach": (6, 3),
        "Push": (18, 3),
        "Slide": (18, 3),
        "PickAndPlace": (19, 3),
        "Stack": (31, 6),
        "Flip": (20, 4),
    }[task]
    assert obs["observation"].shape == (n_obs,) and obs["desired_goal"].shape == (n_goal,)
    act = env.action_space.sample()
    gripper = 0 if task in ("Reach", "Push", "Slide") else 1
    assert act.shape == ((7 if "Joints" in gid else 3) + gripper,)
    obs, reward, terminated, truncated, info = env.step(act)
    goal_env = env.unwrapped
    r = goal_env.compute_reward(obs["achieved_goal"], obs["desired_goal"], info)
    assert r.dtype == np.float32 and r.shape == ()
    assert float(r) == pytest.approx(reward, abs=1e-6)
    assert bool(goal_env.compute_terminated(obs["achieved_goal"], obs["desired_goal"], info)) == terminated
    assert not goal_env.compute_truncated(obs["achieved_goal"], obs["desired_goal"], info)
    # Batched as HER relabels: the second row reaches its own goal.
    achieved = np.stack([obs["achieved_goal"], obs["desired_goal"]])
    desired = np.stack([obs["desired_goal"], obs["desired_goal"]])
    rewards = goal_env.compute_reward(achieved, desired, [info, info])
    assert rewards.shape == (2,) and rewards.dtype == np.float32
    assert rewards[1] == pytest.approx(0.0, abs=1e-6)  # Flip: 1 - <q, q>^2 of a float32 q
    if "Dense" not in gid:
        assert set(np.unique(rewards)) <= {-1.0, 0.0}
    # A leading shape of (2, 1) keeps its shape.
    assert goal_env.compute_reward(achieved[:, None], desired[:, None]).shape == (2, 1)


def test_goal_pairs_are_checked():
    env = gym.make("praxis/PandaPush-v3").unwrapped
    with pytest.raises(ValueError, match="same shape"):
        env.compute_reward(np.zeros((2, 3)), np.zeros((3, 3)))
    with pytest.raises(ValueError, match="achieved_goal"):
        env.compute_reward(np.zeros((2, 4)), np.zeros((2, 4)))
    with pytest.raises(ValueError, match="not finite"):
        env.compute_reward(np.array([0.0, np.nan, 0.0]), np.zeros(3))
    with pytest.raises(ValueError, match="not goal-conditioned"):
        gym.make("praxis/PandaReach-v0").unwrapped._env.compute_reward(np.zeros((1, 3)), np.zeros((1, 3)))


def test_only_goal_conditioned_envs_have_the_goal_functions():
    # hasattr(env, "compute_reward") is how Stable-Baselines3's checker and HER tell a goal env.
    flat, goal = gym.make("praxis/PointReach-v0"), gym.make("praxis/PointGoal-v0")
    for name in ("compute_reward", "compute_terminated", "compute_truncated"):
        assert not hasattr(flat.unwrapped, name), name
        assert callable(getattr(goal.unwrapped, name)), name
    with pytest.raises(AttributeError, match="PointReach-v0 is not goal-conditioned"):
        flat.unwrapped.compute_reward(np.zeros(2), np.zeros(2))
    assert goal.get_wrapper_attr("compute_reward")(np.zeros(2), np.zeros(2)) == 0.0


def test_reset_options_place_the_goal_and_the_object():
    env = gym.make("praxis/PandaPush-v3")
    obs, _ = env.reset(seed=0, options={"target": [0.1, -0.1, 0.02], "object": [-0.1, 0.05, 0.02]})
    np.testing.assert_allclose(obs["desired_goal"], [0.1, -0.1, 0.02], atol=1e-7)
    np.testing.assert_allclose(obs["achieved_goal"], [-0.1, 0.05, 0.02], atol=1e-7)
    with pytest.raises(ValueError, match="outside the range"):
        env.reset(options={"target": [0.5, 0.0, 0.02]})
    with pytest.raises(ValueError, match="unknown reset option 'cube'"):
        env.reset(options={"cube": [0.0, 0.0, 0.02]})
    with pytest.raises(ValueError, match="no object"):
        gym.make("praxis/PandaReach-v3").reset(options={"object": [0.0, 0.0, 0.02]})
    with pytest.raises(ValueError, match="not finite"):
        env.step(np.array([0.0, np.nan, 0.0]))


def test_the_native_vector_env_returns_dicts_of_arrays_as_gymnasiums_sync_env():
    n = 3
    native = gym.make_vec(
        "praxis/PandaPushDense-v3",
        num_envs=n,
        vectorization_mode="vector_entry_point",
        autoreset_mode=AutoresetMode.SAME_STEP,
        max_episode_steps=4,
    )
    reference = SyncVectorEnv(
        [lambda: gym.make("praxis/PandaPushDense-v3", max_episode_steps=4) for _ in range(n)],
        autoreset_mode=AutoresetMode.SAME_STEP,
    )
    assert native.single_observation_space == reference.single_observation_space
    a, _ = native.reset(seed=7)
    b, _ = reference.reset(seed=7)
    for key in b:
        np.testing.assert_array_equal(a[key], b[key])
    rng = np.random.default_rng(0)
    for _ in range(6):
        act = rng.uniform(-1, 1, size=(n, 3))
        a, ra, ta, tra, ia = native.step(act)
        b, rb, tb, trb, ib = reference.step(act)
        for key in b:
            assert a[key].dtype == np.float32
            np.testing.assert_array_equal(a[key], b[key])
        np.testing.assert_allclose(ra, rb, rtol=1e-6)
        np.testing.assert_array_equal(tra, trb)
        if trb.any():
            for i in np.flatnonzero(trb):
                for key in b:
                    np.testing.assert_array_equal(ia["final_obs"][i][key], ib["final_obs"][i][key])
    rewards = native.unwrapped.compute_reward(a["achieved_goal"], a["desired_goal"], None)
    np.testing.assert_allclose(rewards, ra, rtol=1e-6)


def test_copy_false_reuses_the_dict_arrays():
    v = praxis.PraxisVectorEnv("PandaReach-v3", num_envs=2, copy=False)
    a, _ = v.reset(seed=0)
    b, *_ = v.step(np.zeros((2, 3)))
    assert all(a[k] is b[k] for k in a)
