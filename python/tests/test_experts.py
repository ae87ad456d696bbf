"""The panda-gym tasks' scripted experts from Python (`praxis.experts`), the grasping
tasks' layouts, and demonstrations recorded by the CLI in robomimic's layout."""

from __future__ import annotations

import json

import gymnasium as gym
import numpy as np
import pytest

from praxis.experts import Expert, flat_observation


def run(gid, seed, expert):
    env = gym.make(gid)
    obs, _ = env.reset(seed=seed)
    expert.reset()
    while True:
        obs, _, terminated, truncated, info = env.step(expert(obs))
        if terminated or truncated:
            return bool(info["is_success"])


@pytest.mark.parametrize(
    "task,obs,goal,act",
    [("PickAndPlace", 19, 3, 4), ("Stack", 31, 6, 4), ("Flip", 20, 4, 4), ("PickAndPlaceJoints", 19, 3, 8)],
)
def test_the_grasping_tasks_have_panda_gyms_layouts(task, obs, goal, act):
    env = gym.make(f"praxis/Panda{task}-v3")
    o, info = env.reset(seed=1)
    assert env.observation_space["observation"].shape == (obs,)
    assert env.observation_space["desired_goal"].shape == (goal,)
    assert env.action_space.shape == (act,)
    assert o["observation"][6] == 0.0  # the fingers start closed
    assert "is_success" in info


def test_the_experts_solve_pick_and_place_and_stack():
    wins = {
        t: sum(run(f"praxis/Panda{t}-v3", s, Expert(f"Panda{t}-v3")) for s in range(10))
        for t in ["PickAndPlace", "Stack"]
    }
    assert wins["PickAndPlace"] >= 8, wins
    assert wins["Stack"] >= 5, wins


def test_an_expert_reads_dicts_and_flat_vectors_alike():
    env = gym.make("praxis/PandaPush-v3")
    obs, _ = env.reset(seed=0)
    e = Expert("praxis/PandaPush-v3")
    a = e(obs)
    assert a.dtype == np.float32 and a.shape == (3,)
    np.testing.assert_array_equal(a, e(flat_observation(obs)))
    action, state = e.predict(obs)
    np.testing.assert_array_equal(action, a)
    assert state is None


def test_bad_ids_and_observations_are_value_errors():
    with pytest.raises(ValueError, match="PandaJuggle-v3"):
        Expert("PandaJuggle-v3")
    e = Expert("PandaStack-v3")
    with pytest.raises(ValueError, match="43"):
        e(np.zeros(10))
    with pytest.raises(ValueError, match="desired_goal"):
        e({"observation": np.zeros(31), "achieved_goal": np.zeros(6)})
    bad = np.zeros(43)
    bad[2] = np.nan
    with pytest.raises(ValueError, match="value 2"):
        e(bad)


def test_reset_options_place_the_second_cube_and_flips_goal():
    env = gym.make("praxis/PandaStack-v3")
    o, _ = env.reset(seed=0, options={"target": [0.1, 0.0, 0.02], "object2": [-0.1, 0.05, 0.06]})
    np.testing.assert_allclose(o["desired_goal"], [0.1, 0.0, 0.02, 0.1, 0.0, 0.06], atol=1e-7)
    np.testing.assert_allclose(o["observation"][19:22], [-0.1, 0.05, 0.06], atol=1e-7)
    flip = gym.make("praxis/PandaFlip-v3")
    q = [0.0, 0.0, np.sqrt(0.5), np.sqrt(0.5)]
    o, _ = flip.reset(seed=0, options={"goal_quaternion": q})
    np.testing.assert_allclose(o["desired_goal"], q, atol=1e-7)
    with pytest.raises(ValueError, match="unit quaternion"):
        flip.reset(options={"goal_quaternion": [0, 0, 0, 2]})
    with pytest.raises(ValueError, match="object2"):
        gym.make("praxis/PandaPickAndPlace-v3").reset(options={"object2": [0, 0, 0.06]})


def test_recorded_demonstrations_have_robomimics_layout(cli, tmp_path):
    h5py = pytest.importorskip("h5py")
    out = tmp_path / "demos.h5"
    r = cli(
        "env", "record", "PandaPickAndPlace-v3", "--policy", "expert", "--episodes", "3", "--seed", "4", "--out", out
    )
    assert r.returncode == 0, r.stderr
    with h5py.File(out, "r") as f:
        data = f["data"]
        args = json.loads(data.attrs["env_args"])
        assert args["env_name"] == "praxis/PandaPickAndPlace-v3" and args["env_type"] == 2
        demos = sorted(data.keys())
        assert demos == ["demo_0", "demo_1", "demo_2"]
        total = 0
        for name in demos:
            d = data[name]
            n = int(d.attrs["num_samples"])
            total += n
            assert d["actions"].shape == (n, 4)
            assert d["rewards"].shape == (n,) and d["dones"].shape == (n,)
            assert d["dones"][-1] == 1 and d["dones"][:-1].sum() == 0
            for group, key, width in [
                ("obs", "observation", 19),
                ("obs", "desired_goal", 3),
                ("next_obs", "achieved_goal", 3),
            ]:
                assert d[group][key].shape == (n, width)
            # The next observation of a step is the observation of the one after it.
            np.testing.assert_array_equal(d["next_obs"]["observation"][:-1], d["obs"]["observation"][1:])
        assert int(data.attrs["total"]) == total
    # The recorded actions replay to the recorded observations in a fresh env.
    env = gym.make("praxis/PandaPickAndPlace-v3")
    with h5py.File(out, "r") as f:
        o, _ = env.reset(seed=4)
        d = f["data"]["demo_0"]
        np.testing.assert_allclose(o["observation"], d["obs"]["observation"][0], atol=1e-6)
        for t in range(int(d.attrs["num_samples"])):
            o, *_ = env.step(d["actions"][t])
        np.testing.assert_allclose(o["observation"], d["next_obs"]["observation"][-1], atol=1e-6)
    again = cli("env", "record", "PandaPickAndPlace-v3", "--episodes", "1", "--out", out, check=False)
    assert again.returncode != 0 and "exists" in again.stderr


def test_experts_need_a_panda_gym_task(cli):
    r = cli("env", "run", "PointReach-v0", "--policy", "expert", check=False)
    assert r.returncode != 0 and "no scripted expert" in r.stderr


def test_praxis_exports_the_experts_module():
    import praxis.experts

    assert praxis.experts.Expert is Expert
    assert praxis.__version__
