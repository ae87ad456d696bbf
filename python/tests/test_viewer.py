"""The Rerun viewer: recordings written by praxis.wrappers.RerunRecorder and by the CLI's
--rrd, read back with Rerun's own dataframe API (its server and catalog client)."""

from __future__ import annotations

import contextlib
import copy
import os
import socket
import subprocess
import time
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import praxis
from praxis.wrappers import RerunRecorder

rr = pytest.importorskip(
    "rerun", reason='the viewer tests need Rerun\'s SDK: pip install "rerun-sdk[datafusion]==0.36.*"'
)
pytest.importorskip("datafusion", reason="reading recordings back needs rerun-sdk[datafusion]")


def read_back(path, index="step"):
    """The recording as an Arrow table, one row per place on `index`."""
    with rr.server.Server(datasets={"d": [str(path)]}) as server:
        client = server.client()  # kept alive while the query runs
        return client.get_dataset("d").reader(index=index).to_arrow_table()


@contextlib.contextmanager
def headless_viewer():
    """A headless Rerun viewer (`rerun --serve-grpc`, the gRPC server without a window)
    listening on Rerun's port 9876 while the block runs; skips where there is no viewer
    binary or the port is taken."""
    try:
        import rerun_cli
    except ImportError:
        pytest.skip("no Rerun viewer binary (rerun-sdk installs rerun_cli)")
    # The viewer binary itself (`rerun` on PATH from pip is a launcher of it).
    viewer = Path(rerun_cli.__file__).parent / "rerun"
    if not viewer.exists():
        pytest.skip(f"no Rerun viewer binary at {viewer}")
    with socket.socket() as s:
        if s.connect_ex(("127.0.0.1", 9876)) == 0:
            pytest.skip("something already listens on Rerun's port 9876")
    server = subprocess.Popen(
        [str(viewer), "--serve-grpc", "--port", "9876"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
    )
    try:
        for _ in range(100):
            with socket.socket() as s:
                if s.connect_ex(("127.0.0.1", 9876)) == 0:
                    break
            time.sleep(0.1)
        assert server.poll() is None, "rerun --serve-grpc exited"
        yield
    finally:
        server.kill()
        server.wait(timeout=10)


def column(table, entity, component):
    name = f"{entity}:{component}"
    assert name in table.column_names, f"{name} not in {table.column_names}"
    return table.column(name).to_pylist()


def present(values):
    return [v for v in values if v is not None]


def test_recorder_logs_robot_objects_goals_and_the_end_effector_path(tmp_path):
    path = tmp_path / "push.rrd"
    env = RerunRecorder(gym.make("praxis/PandaPush-v3"), save=path)
    obs, _ = env.reset(seed=3)
    ee = [obs["observation"][:3].copy()]
    for _ in range(10):
        obs, *_ = env.step(env.action_space.sample())
        ee.append(obs["observation"][:3].copy())
    obs, _ = env.reset(seed=4)
    ee.append(obs["observation"][:3].copy())
    for _ in range(4):
        obs, *_ = env.step(env.action_space.sample())
        ee.append(obs["observation"][:3].copy())
    env.close()

    table = read_back(path)
    steps = table.column("step").to_pylist()
    assert steps == list(range(16))  # 2 resets + 14 steps, one place each
    # Every link's frame at every reset and step.
    links = praxis._praxis.Env("PandaPush-v3", {}).view()["robot"]["links"]
    for link in ("panda_link0", "panda_link7", "panda_hand"):
        assert link in links
        assert len(present(column(table, f"/world/robot/{link}", "Transform3D:translation"))) == 16
    # The link meshes (static) and the cube, its goal, the reward.
    assert any(c.startswith("/world/robot/panda_link3/0:Mesh3D") for c in table.column_names)
    assert len(present(column(table, "/world/object/0", "Transform3D:translation"))) == 16
    assert present(column(table, "/world/goal/0", "Mesh3D:vertex_positions"))
    assert len(present(column(table, "/reward", "Scalars:scalars"))) == 14
    assert len(present(column(table, "/info/is_success", "Scalars:scalars"))) == 16
    # The logged end-effector path is the observation's (float32 in the recording).
    logged = np.array([p[0] for p in column(table, "/world/end_effector", "Points3D:positions")])
    np.testing.assert_allclose(logged, np.array(ee), atol=1e-5)


def test_pitch_logs_the_boards_the_ball_and_its_flight(tmp_path):
    path = tmp_path / "pitch.rrd"
    env = RerunRecorder(gym.make("praxis/Pitch-v0"), save=path)
    env.reset(seed=0)
    env.step(np.zeros(4))
    env.close()
    table = read_back(path)
    for board in range(1, 10):
        assert present(column(table, f"/world/board/{board}", "Transform3D:translation"))
    flight = present(column(table, "/world/ball_flight", "LineStrips3D:strips"))
    assert len(flight) == 1 and len(flight[0][0]) > 10
    assert len(present(column(table, "/world/ball", "Transform3D:translation"))) == 2


def test_rgb_array_frames_are_logged_and_results_pass_through(tmp_path):
    path = tmp_path / "reach.rrd"
    plain = gym.make("praxis/PandaReach-v0")
    env = RerunRecorder(gym.make("praxis/PandaReach-v0", render_mode="rgb_array", width=64, height=48), save=path)
    a, _ = plain.reset(seed=1)
    b, _ = env.reset(seed=1)
    np.testing.assert_array_equal(a, b)
    for k in range(3):
        action = np.full(3, 0.3 * (k - 1))
        ra = plain.step(action)
        rb = env.step(action)
        np.testing.assert_array_equal(ra[0], rb[0])
        assert ra[1:4] == rb[1:4]
    env.close()
    table = read_back(path)
    assert len(present(column(table, "/camera/image", "Image:buffer"))) == 4


def test_recorder_refuses_envs_that_are_not_praxis_and_needs_a_destination():
    with pytest.raises(TypeError, match="praxis envs"):
        RerunRecorder(gym.make("CartPole-v1"), save="x.rrd")
    with pytest.raises(ValueError, match="save=PATH or spawn=True"):
        RerunRecorder(gym.make("praxis/PointReach-v0"))


def test_human_mode_streams_to_a_listening_viewer_and_copies_without_it(tmp_path):
    """`render_mode="human"` connects to a viewer on Rerun's port: here a headless one
    (`rerun --serve-grpc`, the gRPC server without a window)."""
    with headless_viewer():
        env = gym.make("praxis/PandaPush-v3", render_mode="human")
        assert "human" in env.metadata["render_modes"]
        env.reset(seed=0)
        assert env.render() is None
        env.step(np.zeros(3))
        twin = copy.deepcopy(env.unwrapped)
        assert twin._human is None
        a, b = twin.step(np.zeros(3))[0], env.step(np.zeros(3))[0]
        np.testing.assert_array_equal(a["observation"], b["observation"])
        env.close()


def test_cli_rrd_holds_the_trace_path(cli, tmp_path):
    """The Rust recorder (`praxis env run --rrd`): its end-effector path is the trace's."""
    rrd, trace = tmp_path / "run.rrd", tmp_path / "trace.csv"
    p = cli("env", "run", "PandaReach-v0", "--episodes", "2", "--rrd", rrd, "--trace", trace, check=False)
    _needs_viewer_build(p)
    assert "logged to" in p.stdout
    rows = np.genfromtxt(trace, delimiter=",", names=True, dtype=None, encoding=None)
    ee = np.stack([rows["obs_0"], rows["obs_1"], rows["obs_2"]], axis=1)
    table = read_back(rrd)
    logged = np.array([p[0] for p in column(table, "/world/end_effector", "Points3D:positions")])
    assert logged.shape == ee.shape
    np.testing.assert_allclose(logged, ee, atol=1e-5)
    assert len(present(column(table, "/world/robot/panda_link4", "Transform3D:translation"))) == len(ee)


def test_cli_view_without_a_viewer_fails_clearly(tmp_path):
    """`--view` with no viewer listening and none on PATH: a message and a non-zero exit,
    not a hang (or, in a build without the viewer, the build to make)."""
    from conftest import _cli

    with socket.socket() as s:
        if s.connect_ex(("127.0.0.1", 9876)) == 0:
            pytest.skip("a viewer listens on Rerun's port 9876")
    p = subprocess.run(
        [str(_cli()), "env", "run", "PointReach-v0", "--episodes", "1", "--view"],
        capture_output=True,
        text=True,
        env={"PATH": str(tmp_path)},
        timeout=60,
    )
    assert p.returncode == 2, p.stderr
    assert "no Rerun viewer" in p.stderr or "built without the viewer" in p.stderr, p.stderr


def _needs_viewer_build(p):
    if p.returncode != 0 and "built without the viewer" in p.stderr:
        # CI's second run of these tests names the viewer build: a skip there is a failure.
        assert not os.environ.get("PRAXIS_REQUIRE_VIEWER"), "PRAXIS_REQUIRE_VIEWER is set but " + p.stderr
        pytest.skip("this praxis binary was built without --features viewer (scripts/test_viewer.sh builds it)")
    assert p.returncode == 0, p.stderr


def test_cli_rl_eval_rrd_logs_every_evaluation_episode(cli, train_cli, tmp_path):
    run = tmp_path / "ppo"
    rrd = tmp_path / "eval.rrd"
    probe = cli("env", "run", "PointReach-v0", "--episodes", "1", "--rrd", tmp_path / "probe.rrd", check=False)
    _needs_viewer_build(probe)
    train_cli(
        "rl",
        "train",
        "--preset",
        "point",
        "--total-timesteps",
        "800",
        "--n-steps",
        "100",
        "--hidden",
        "8,8",
        "--out",
        run,
    )
    p = cli("rl", "eval", "--policy", run, "--episodes", "3", "--rrd", rrd, check=False)
    _needs_viewer_build(p)
    table = read_back(rrd)
    events = present(column(table, "/events", "TextLog:text"))
    assert len(events) == 3 and all("PointReach-v0" in e[0] for e in events)
    assert present(column(table, "/world/goal", "Transform3D:translation"))
    assert len(present(column(table, "/world/end_effector", "Points3D:positions"))) == table.num_rows


def test_cli_pitch_test_rrd_logs_one_pitch_per_board(cli, train_cli, tmp_path):
    """`praxis pitch test --rrd`: the nine test pitches of a (briefly) trained System 1."""
    probe = cli("env", "run", "PointReach-v0", "--episodes", "1", "--rrd", tmp_path / "probe.rrd", check=False)
    _needs_viewer_build(probe)
    run = tmp_path / "pitch"
    quick = ["max_rounds=2", "pso_iterations=4", "finetune_epochs=300", "curve_runs=2", "curve_epochs=30"]
    quick += ["random_points=5", "baselines=false", "accept_distance=0.3"]
    train_cli("pitch", "train", "--out", run, "--seed", "2", *[a for q in quick for a in ("--set", q)])
    rrd = tmp_path / "pitches.rrd"
    p = cli("pitch", "test", "--model", run, "--rrd", rrd, check=False)
    _needs_viewer_build(p)
    table = read_back(rrd)
    assert table.num_rows == 9
    assert len(present(column(table, "/world/ball_flight", "LineStrips3D:strips"))) == 9
    assert len(present(column(table, "/info/distance", "Scalars:scalars"))) == 9


def test_cli_view_streams_to_a_listening_viewer(cli, tmp_path):
    """`praxis env run --view` with a (headless) viewer on Rerun's port: it logs there and
    ends, the last messages flushed."""
    probe = cli("env", "run", "PointReach-v0", "--episodes", "1", "--rrd", tmp_path / "probe.rrd", check=False)
    _needs_viewer_build(probe)
    with headless_viewer():
        p = cli("env", "run", "PandaPush-v3", "--policy", "expert", "--episodes", "2", "--view")
        assert "logged to the Rerun viewer" in p.stdout
