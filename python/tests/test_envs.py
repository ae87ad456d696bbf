"""Every praxis env as a Gymnasium env: Gymnasium's checker, seeding, info, rendering,
errors, and the same trajectories as the Rust env."""

from __future__ import annotations

import csv
import io
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from gymnasium.utils.passive_env_checker import env_render_passive_checker

import praxis

# The thesis's Panda envs take actions in radians (rad/s), not in [-1, 1]; Gymnasium's
# checker recommends normalised actions for them, which `normalize_action=True` gives.
NORMALIZE_HINT = "we recommend using a symmetric and normalized space"


def checker_warnings(env) -> list:
    """Gymnasium's checker, its render check made on every mode but `human` (which starts a
    Rerun viewer: tests/test_viewer.py checks it against a headless one)."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped, skip_render_check=True)
        spec = env.unwrapped.spec
        for mode in env.unwrapped.metadata["render_modes"]:
            if mode == "human":
                continue
            other = spec.make(render_mode=mode, **spec.kwargs)
            other.reset(seed=0)
            env_render_passive_checker(other)
            other.close()
    return [str(w.message) for w in caught]


def test_every_registry_id_is_registered():
    ids = [f"praxis/{i}" for i, *_ in praxis._praxis.registry()]
    assert ids == praxis.env_ids()
    assert len(ids) >= 4
    for gid in ids:
        assert gid in gym.registry
        assert gym.registry[gid].vector_entry_point is not None


@pytest.mark.parametrize("gid", praxis.env_ids())
def test_check_env_passes(gid):
    found = checker_warnings(gym.make(gid))
    if gid.startswith("praxis/PandaEnv") or gid.startswith("praxis/PandaTargetEnv"):
        assert all(NORMALIZE_HINT in w for w in found), found
        found = checker_warnings(gym.make(gid, normalize_action=True))
    assert found == []


@pytest.mark.parametrize(
    "config",
    [
        {"sim": "dynamic", "control": "position"},
        {"sim": "reset-based", "control": "position"},
        {"targets": "box"},
        {"targets": "reachable", "dof": ["SHOULDER", "ELBOW"]},
        {"dof": "SHOULDER,ELBOW", "observe_gripper": True, "reward": "distance-energy", "k": 0.5},
    ],
)
def test_check_env_passes_for_panda_target_variants(config):
    assert checker_warnings(gym.make("praxis/PandaTargetEnv-v0", normalize_action=True, **config)) == []


def test_check_env_velocity_control_only_warns_of_joint_limit_overshoot():
    """Under velocity control the physics lets a joint pass its limit by a few mm or mrad
    (rapier's limit constraint is soft; inelastic stops are issue 18), so the observation
    can leave the space declared from the URDF limits: that is the only warning."""
    found = checker_warnings(gym.make("praxis/PandaTargetEnv-v0", normalize_action=True, control="velocity"))
    assert all("not within the observation space" in w for w in found), found


def test_spaces_are_float64_boxes_with_the_env_bounds():
    env = gym.make("praxis/PandaTargetEnv-v0", dof=["SHOULDER", "ELBOW"])
    assert isinstance(env.observation_space, gym.spaces.Box)
    assert env.observation_space.dtype == np.float64
    assert env.action_space.dtype == np.float64
    assert env.action_space.shape == (2,)
    assert env.observation_space.shape == (7,)  # θ, τ of 2 joints + target
    robot = praxis.Robot.panda()
    lim = robot.limits[robot.dof_mask("SHOULDER,ELBOW")]
    np.testing.assert_array_equal(env.action_space.low, lim[:, 0])
    np.testing.assert_array_equal(env.action_space.high, lim[:, 1])
    obs, _ = env.reset(seed=0)
    assert obs.dtype == np.float64 and obs in env.observation_space


def test_the_issue_example_makes_a_two_dof_reach_env():
    env = gym.make("praxis/PandaReach-v0", render_mode="rgb_array", dof="SHOULDER,ELBOW", terminate_on_success=False)
    obs, _ = env.reset(seed=0)
    for _ in range(3):
        obs2, *_ = env.step(np.array([1.0, 0.0, 0.0]))
    # SHOULDER and ELBOW cannot move sideways, beyond the few µm that PyBullet's iterative
    # motor solve lets the held joints drift.
    assert abs(obs2[1] - obs[1]) < 1e-4
    assert abs(obs2[0] - obs[0]) + abs(obs2[2] - obs[2]) > 0.01
    assert env.render().shape == (240, 320, 3)


def test_typed_config_keywords():
    a = gym.make("praxis/PandaReach-v0", timestep=0.01, frame_skip=4, terminate_on_success=False)
    b = gym.make("praxis/PandaReach-v0", timestep="0.01", frame_skip="4", terminate_on_success="false")
    oa, _ = a.reset(seed=5)
    ob, _ = b.reset(seed=5)
    np.testing.assert_array_equal(oa, ob)
    act = np.array([0.3, -0.2, 0.5])
    np.testing.assert_array_equal(a.step(act)[0], b.step(act)[0])
    assert a.unwrapped.metadata["render_fps"] == pytest.approx(25.0)


@pytest.mark.parametrize(
    "kwargs, key",
    [
        ({"no_such_key": 1}, "no_such_key"),
        ({"timestep": -1.0}, "timestep"),
        ({"control": "torque"}, "control"),
        ({"dof": ["SHOULDER", "NOSE"]}, "NOSE"),
        ({"observe_gripper": {"a": 1}}, "observe_gripper"),
    ],
)
def test_bad_config_raises_value_error_naming_the_key(kwargs, key):
    with pytest.raises(ValueError, match=key):
        gym.make("praxis/PandaTargetEnv-v0", **kwargs)


def test_seeded_reset_then_unseeded_resets_continue_the_stream():
    def firsts(env, n):
        out = [env.reset(seed=42)[0]]
        out += [env.reset()[0] for _ in range(n)]
        return np.array(out)

    a = firsts(gym.make("praxis/PandaTargetEnv-v0"), 4)
    b = firsts(gym.make("praxis/PandaTargetEnv-v0"), 4)
    np.testing.assert_array_equal(a, b)
    # targets differ from episode to episode
    assert len({tuple(r[-3:]) for r in a}) == 5
    # an unseeded first reset draws a seed from OS entropy, as Gymnasium does
    c = [gym.make("praxis/PointReach-v0").reset()[0] for _ in range(3)]
    assert not all(np.array_equal(c[0], x) for x in c[1:])


def test_reset_options():
    env = gym.make("praxis/PandaTargetEnv-v0")
    obs, info = env.reset(seed=0, options={"target": [0.3, 0.1, 0.4]})
    np.testing.assert_array_equal(obs[-3:], [0.3, 0.1, 0.4])
    np.testing.assert_array_equal(info["target"], [0.3, 0.1, 0.4])
    with pytest.raises(ValueError, match="colour"):
        env.reset(options={"colour": "red"})
    with pytest.raises(ValueError, match="target"):
        env.reset(options={"target": [1.0, 2.0]})


def test_info_carries_reward_terms_distance_energy_and_success():
    env = gym.make("praxis/PandaReach-v0")
    env.reset(seed=1)
    _, reward, _, _, info = env.step(env.action_space.sample())
    assert {"distance", "energy", "is_success"} <= set(info)
    assert isinstance(info["is_success"], bool)
    assert reward == pytest.approx(-info["distance"])
    env = gym.make("praxis/PandaTargetEnv-v0", reward="distance-energy")
    env.reset(seed=1)
    _, reward, _, _, info = env.step(env.action_space.sample())
    assert reward == pytest.approx(info["reward_distance"] + info["reward_energy"])
    assert info["energy"] > 0
    assert info["is_success"] == (info["distance"] < 0.05)
    env = gym.make("praxis/PointReach-v0")
    env.reset(seed=1)
    assert "is_success" in env.step(np.zeros(2))[4]


def test_success_terminates_panda_reach_and_sb3_reads_is_success():
    env = gym.make("praxis/PandaReach-v0")
    obs, _ = env.reset(seed=3)
    for _ in range(50):
        # move the end effector straight at the goal (obs: ee position, velocity, goal)
        obs, _, terminated, truncated, info = env.step(np.clip(10 * (obs[-3:] - obs[:3]), -1, 1))
        if terminated or truncated:
            break
    assert terminated and info["is_success"]


def test_render_returns_uint8_rgb_frames():
    env = gym.make("praxis/PandaReach-v0", render_mode="rgb_array", width=64, height=48)
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == (48, 64, 3) and frame.dtype == np.uint8
    assert frame.std() > 0
    plain = gym.make("praxis/PandaReach-v0")
    plain.reset(seed=0)
    assert plain.render() is None
    with pytest.raises(ValueError, match="render_mode"):
        praxis.env.PointReach_v0(render_mode="rgb_array")


def test_the_pitching_humanoid_renders_like_the_panda():
    env = gym.make("praxis/Pitch-v0", render_mode="rgb_array")
    assert "rgb_array" in env.metadata["render_modes"]
    env.reset(seed=1)
    start = env.render()
    assert start.shape == (240, 320, 3) and start.dtype == np.uint8
    env.step(np.zeros(4))
    thrown = env.render()
    assert thrown.shape == start.shape and not np.array_equal(thrown, start)


def test_time_limit_is_gymnasiums():
    env = gym.make("praxis/PointReach-v0", max_episode_steps=5)
    assert isinstance(env, gym.wrappers.TimeLimit) or "TimeLimit" in repr(env)
    env.reset(seed=0)
    flags = [env.step(np.zeros(2))[3] for _ in range(5)]
    assert flags == [False] * 4 + [True]
    assert gym.make("praxis/PandaReach-v0").spec.max_episode_steps == 50


def test_nan_action_and_wrong_shape_raise_value_error():
    env = gym.make("praxis/PandaReach-v0")
    env.reset(seed=0)
    with pytest.raises(ValueError, match="not finite"):
        env.unwrapped.step(np.array([np.nan, 0.0, 0.0]))
    with pytest.raises(ValueError, match="3"):
        env.unwrapped.step(np.zeros(4))
    # the env is still usable
    env.step(np.zeros(3))


def test_step_before_reset_and_after_close_raise_praxis_error():
    env = praxis.env.PointReach_v0()
    with pytest.raises(praxis.PraxisError, match="reset"):
        env.step(np.zeros(2))
    env.close()
    env.close()  # twice is allowed
    with pytest.raises(praxis.PraxisError, match="closed"):
        env.reset(seed=0)


def read_trace(text: str):
    rows = list(csv.DictReader(io.StringIO(text)))
    obs_keys = [k for k in rows[0] if k.startswith("obs_")]
    return [
        (
            r["kind"],
            np.array([float(r[k]) for k in obs_keys]),
            float(r["reward"]),
            r["terminated"] == "true",
            r["truncated"] == "true",
        )
        for r in rows
    ]


@pytest.mark.parametrize(
    "env_id, config",
    [
        ("PandaReach-v0", {}),
        ("PandaTargetEnv-v0", {"dof": "SHOULDER,ELBOW", "reward": "distance-energy"}),
        ("PandaTargetEnv-v0", {"sim": "reset-based"}),
        ("PointReach-v0", {}),
    ],
)
def test_python_steps_exactly_as_the_rust_env(cli, tmp_path, env_id, config):
    """The same seed and actions give bit-identical observations, rewards and flags from
    Python (through gymnasium.make) and from the Rust CLI (`praxis env replay`)."""
    env = gym.make(f"praxis/{env_id}", max_episode_steps=10**6, **config)
    rng = np.random.default_rng(7)
    actions = rng.uniform(env.action_space.low, env.action_space.high, size=(300, env.action_space.shape[0]))
    path = tmp_path / "actions.csv"
    np.savetxt(path, actions, delimiter=",", fmt="%.17g")
    args = ["env", "replay", env_id, "--actions", path, "--seed", 11]
    for k, v in config.items():
        args += ["--config", f"{k}={v}"]
    rust = read_trace(cli(*args, "--config", "max_episode_steps=0").stdout)

    python = []
    obs, _ = env.reset(seed=11)
    python.append(("reset", obs, 0.0, False, False))
    for i, a in enumerate(actions):
        obs, r, te, tr, _ = env.step(a)
        python.append(("step", obs, r, te, tr))
        if (te or tr) and i + 1 < len(actions):
            obs, _ = env.reset()
            python.append(("reset", obs, 0.0, False, False))
    assert len(rust) == len(python)
    for (rk, ro, rr, rte, rtr), (pk, po, pr, pte, ptr) in zip(rust, python):
        assert (rk, rte, rtr) == (pk, pte, ptr)
        np.testing.assert_array_equal(ro, po)
        assert rr == pr


CLEANRL_STACK = """
import gymnasium as gym, numpy as np

def make_env(env_id, gamma=0.99):
    # CleanRL's ppo_continuous_action.make_env with the one Gymnasium 1.x edit
    # (TransformObservation's observation space).
    def thunk():
        env = gym.make(env_id)
        env = gym.wrappers.FlattenObservation(env)
        env = gym.wrappers.RecordEpisodeStatistics(env)
        env = gym.wrappers.ClipAction(env)
        env = gym.wrappers.NormalizeObservation(env)
        env = gym.wrappers.TransformObservation(env, lambda obs: np.clip(obs, -10, 10), env.observation_space)
        env = gym.wrappers.NormalizeReward(env, gamma=gamma)
        env = gym.wrappers.TransformReward(env, lambda reward: np.clip(reward, -10, 10))
        return env
    return thunk

envs = gym.vector.SyncVectorEnv([make_env("praxis:praxis/PandaReach-v3") for _ in range(2)])
obs, _ = envs.reset(seed=1)
envs.action_space.seed(1)
assert obs.shape == (2, 12), obs.shape
returns = []
for _ in range(120):
    obs, reward, term, trunc, infos = envs.step(envs.action_space.sample())
    # The second edit: episode statistics from the merged info, not final_info.
    for i in np.flatnonzero(infos.get("_episode", [])):
        returns.append((float(infos["episode"]["r"][i]), int(infos["episode"]["l"][i])))
assert len(returns) >= 2 and all(1 <= l <= 50 for _, l in returns), returns
print("episodes", len(returns))
"""


def test_cleanrl_wrapper_stack_with_the_module_prefix_from_a_fresh_interpreter():
    # gym.make("praxis:praxis/<id>") imports praxis itself: what a script that only gets
    # an id string (CleanRL's --env-id) relies on.
    import subprocess
    import sys

    out = subprocess.run([sys.executable, "-c", CLEANRL_STACK], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert "episodes" in out.stdout


@pytest.mark.parametrize(("name", "ee"), [("ur5", "ee_link"), ("iiwa14", "lbr_iiwa_link_7"), ("xarm6", "link6")])
def test_your_own_robot_in_the_thesis_env(name, ee):
    # Three makers' arms from the URDF corpus (crates/praxis-env/tests/fixtures/robots/).
    from pathlib import Path

    urdf = Path(__file__).resolve().parents[2] / "crates/praxis-env/tests/fixtures/robots" / name / f"{name}.urdf"
    env = gym.make("praxis/PandaTargetEnv-v0", robot=str(urdf), ee_link=ee, normalize_action=True)
    check_env(env.unwrapped, skip_render_check=True)
    dof = praxis.Robot.from_urdf(str(urdf)).dof
    assert env.action_space.shape == (dof,)
    obs, info = env.reset(seed=0)
    assert obs.shape == (2 * dof + 3,)
    _, _, _, _, info = env.step(env.action_space.sample())
    assert "distance" in info and "is_success" in info
    with pytest.raises(ValueError, match="ee_link"):
        gym.make("praxis/PandaTargetEnv-v0", robot=str(urdf), ee_link="no_such_link")


@pytest.mark.parametrize("gid", ["praxis/PandaReach-v0", "praxis/PandaPush-v3", "praxis/PandaTargetEnv-v0"])
def test_the_action_space_samples_what_gymnasiums_box_samples(gid):
    # praxis's BoundedBox draws Box.sample's very values, only faster (benchmarks.md).
    from gymnasium import spaces

    env = gym.make(gid)
    mine = env.action_space
    assert isinstance(mine, spaces.Box) and type(mine).__name__ == "BoundedBox"
    theirs = spaces.Box(mine.low, mine.high, dtype=mine.dtype)
    mine.seed(11)
    theirs.seed(11)
    for _ in range(500):
        a, b = mine.sample(), theirs.sample()
        assert a.dtype == b.dtype and a.shape == b.shape
        np.testing.assert_array_equal(a, b)
    venv = gym.make_vec(gid, num_envs=3, vectorization_mode="vector_entry_point")
    batched = spaces.Box(venv.action_space.low, venv.action_space.high, dtype=venv.action_space.dtype)
    venv.action_space.seed(2)
    batched.seed(2)
    np.testing.assert_array_equal(venv.action_space.sample(), batched.sample())


def test_dtype_float32_rounds_the_float64_trajectory_and_float64_stays_the_default():
    """``dtype="float32"``: spaces, observations and actions in float32 (what SB3
    recommends), the physics in float64 — the observations are the float64 ones rounded."""
    e64 = gym.make("praxis/PandaReach-v0")
    e32 = gym.make("praxis/PandaReach-v0", dtype="float32")
    assert e64.observation_space.dtype == np.float64 and e64.action_space.dtype == np.float64
    assert e32.observation_space.dtype == np.float32 and e32.action_space.dtype == np.float32
    assert e32.action_space.sample().dtype == np.float32
    o64, _ = e64.reset(seed=3)
    o32, _ = e32.reset(seed=3)
    assert o32.dtype == np.float32 and np.array_equal(o32, o64.astype(np.float32))
    rng = np.random.default_rng(0)
    for _ in range(20):
        a = rng.uniform(-1, 1, e32.action_space.shape).astype(np.float32)
        s64 = e64.step(a.astype(np.float64))
        s32 = e32.step(a)
        assert np.array_equal(s32[0], s64[0].astype(np.float32)) and s32[1:4] == s64[1:4]
        assert s32[0] in e32.observation_space
    assert not [w for w in checker_warnings(e32) if "float" in w]


def test_goal_envs_default_to_float32_and_take_float64():
    push = gym.make("praxis/PandaPush-v3")
    assert push.action_space.dtype == np.float32
    assert all(s.dtype == np.float32 for s in push.observation_space.spaces.values())
    wide = gym.make("praxis/PandaPush-v3", dtype=np.float64)
    assert all(s.dtype == np.float64 for s in wide.observation_space.spaces.values())
    o32, _ = push.reset(seed=1)
    o64, _ = wide.reset(seed=1)
    for key in o32:
        assert o64[key].dtype == np.float64 and np.array_equal(o32[key], o64[key].astype(np.float32)), key
    v = praxis.PraxisVectorEnv("PandaPush-v3", num_envs=2, dtype="float64", copy=False)
    obs, _ = v.reset(seed=1)
    assert obs["observation"].dtype == np.float64 and np.array_equal(obs["observation"][0], o64["observation"])
    flat = praxis.PraxisVectorEnv("PointReach-v0", num_envs=2, dtype="float32", copy=False)
    first, _ = flat.reset(seed=0)
    again, *_ = flat.step(np.zeros((2, 2), np.float32))
    assert first.dtype == again.dtype == np.float32 and first is again  # copy=False: one array
    for bad in ("float16", "int64", "fast"):
        with pytest.raises(ValueError, match=f"PandaPush-v3: dtype={bad!r}"):
            gym.make("praxis/PandaPush-v3", dtype=bad)
