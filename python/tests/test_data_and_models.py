"""Datasets through h5py, trained IK controllers and PPO policies from their run folders,
each checked against the CLI."""

from __future__ import annotations

import re

import h5py
import numpy as np
import pytest

import praxis


def test_dataset_is_the_clis_file_and_h5py_reads_it(cli, tmp_path):
    py_path = tmp_path / "py.h5"
    report = praxis.generate_dataset(py_path, 5000, dof=["SHOULDER", "ELBOW"], seed=4, workers=2)
    assert report["drawn"] == 5000 and report["kept"] + report["pruned_floor"] + report["pruned_self_collision"] == 5000
    cli_path = tmp_path / "cli.h5"
    cli(
        "dataset",
        "generate",
        "--samples",
        5000,
        "--dof",
        "SHOULDER,ELBOW",
        "--seed",
        4,
        "--workers",
        1,
        "--out",
        cli_path,
    )
    with h5py.File(py_path, "r") as a, h5py.File(cli_path, "r") as b:
        assert a["cartesian"].shape == (report["kept"], 3)
        assert a["joints"].shape == (report["kept"], 2)  # the enabled joints
        np.testing.assert_array_equal(a["cartesian"][:], b["cartesian"][:])
        np.testing.assert_array_equal(a["joints"][:], b["joints"][:])
        assert a.attrs["robot"] == b.attrs["robot"]
        # every sample's cartesian column is FK of its joints
        robot = praxis.Robot.panda()
        q = robot.expand(a["joints"][:200], ["SHOULDER", "ELBOW"])
        np.testing.assert_allclose(robot.fk(q), a["cartesian"][:200], atol=1e-6)
    assert py_path.read_bytes() == cli_path.read_bytes()


def test_dataset_refuses_to_overwrite_and_bad_settings(tmp_path):
    path = tmp_path / "d.h5"
    praxis.generate_dataset(path, 100)
    before = path.read_bytes()
    with pytest.raises(FileExistsError):
        praxis.generate_dataset(path, 200)
    assert path.read_bytes() == before
    praxis.generate_dataset(path, 200, overwrite=True)
    with h5py.File(path, "r") as f:
        assert f["joints"].shape[0] <= 200
    with pytest.raises(ValueError, match="samples"):
        praxis.generate_dataset(tmp_path / "e.h5", 0)
    with pytest.raises(ValueError, match="NOSE"):
        praxis.generate_dataset(tmp_path / "e.h5", 10, dof=["NOSE"])
    with pytest.raises(FileNotFoundError, match="robot"):
        praxis.generate_dataset(tmp_path / "e.h5", 10, robot="no_such_robot")


@pytest.fixture(scope="module")
def ik_run(cli, tmp_path_factory):
    d = tmp_path_factory.mktemp("ik")
    praxis.generate_dataset(d / "data.h5", 4000, seed=1)
    cli(
        "ik",
        "train",
        "--data",
        d / "data.h5",
        "--out",
        d / "run",
        "--epochs",
        3,
        "--hidden",
        "32,32",
        "--eval-targets",
        20,
    )
    return d / "run"


def test_ik_controller_loads_and_solves_as_the_cli(cli, ik_run):
    c = praxis.load_ik_controller(ik_run)
    assert c.robot == "panda" and len(c.dof_names) == 2
    targets = np.array([[0.3, 0.0, 0.4], [0.2, 0.0, 0.6]])
    q = c.solve(targets)
    assert q.shape == (2, 9)
    np.testing.assert_array_equal(c.solve(targets[0]), q[0])
    np.testing.assert_array_equal(praxis.load_ik_controller(ik_run / "model").solve(targets), q)
    out = cli("ik", "solve", "--model", ik_run, *targets[0]).stdout
    names = praxis.Robot.panda().joint_names
    printed = dict(line.split(" = ") for line in out.splitlines() if " = " in line)
    assert len(printed) == 2
    for name, value in printed.items():
        assert q[0][names.index(name)] == pytest.approx(float(value), abs=5e-7)


def test_loading_errors(tmp_path):
    with pytest.raises(praxis.PraxisError, match="not a trained IK model"):
        praxis.load_ik_controller(tmp_path)
    with pytest.raises(FileNotFoundError, match="nope"):
        praxis.load_policy(tmp_path / "nope")
    with pytest.raises(FileNotFoundError, match="nope"):
        praxis.load_ik_controller(tmp_path / "nope")
    with pytest.raises(praxis.PraxisError, match="not a PPO run folder"):
        praxis.load_policy(tmp_path)


def test_policy_acts_as_rl_eval(cli, tmp_path):
    run = tmp_path / "ppo"
    cli("rl", "train", "--preset", "point", "--total-timesteps", 4000, "--out", run)
    policy = praxis.load_policy(run)
    assert policy.env_id == "praxis/PointReach-v0"
    env = policy.make_env()
    successes = []
    for k in range(5):
        obs, _ = env.reset(seed=10 + k)
        while True:
            obs, _, te, tr, info = env.step(policy.act(obs))
            if te or tr:
                successes.append(info["distance"] < 0.05)
                break
    out = cli("rl", "eval", "--policy", run, "--episodes", 5, "--seed", 10).stdout
    rate = float(out.split("success rate: ")[1].split()[0])
    assert rate == pytest.approx(np.mean(successes))
    batch = policy.act(np.zeros((3, 4)))
    assert batch.shape == (3, 2) and (np.abs(batch) <= 1).all()
    with pytest.raises(ValueError, match="columns"):
        policy.act(np.zeros((3, 5)))


@pytest.mark.parametrize("compression", ["gzip", "lzf"])
def test_datasets_compressed_by_h5py_train_as_the_original(cli, tmp_path, compression):
    """A dataset rewritten by h5py with a compression filter (chunked) reads as the
    original: the same one-epoch training, number for number."""
    plain = tmp_path / "plain.h5"
    praxis.generate_dataset(plain, 3000, dof=["SHOULDER", "ELBOW"], seed=2)
    packed = tmp_path / f"{compression}.h5"
    with h5py.File(plain, "r") as src, h5py.File(packed, "w") as dst:
        dst.attrs.update(dict(src.attrs))
        for name, d in src.items():
            out = dst.create_dataset(name, data=d[...], compression=compression, chunks=True)
            out.attrs.update(dict(d.attrs))
    with h5py.File(packed, "r") as f:
        assert f["joints"].compression == compression
    runs = []
    for path in (plain, packed):
        out = cli(
            "ik", "train", "--data", path, "--out", tmp_path / f"run-{path.stem}", "--epochs", 2, "--eval-targets", 20
        )
        # The losses and accuracy, without the wall time ("2 epochs in 0.1 s").
        runs.append(
            [
                re.sub(r" in [0-9.]+ s", "", line)
                for line in out.stdout.splitlines()
                if "loss" in line or "held-out" in line
            ]
        )
    assert runs[0] == runs[1] and runs[0]


def test_float32_datasets_read_and_other_types_are_named(cli, tmp_path):
    """h5py's float32 columns are widened exactly; an integer column is refused naming the
    dataset."""
    plain = tmp_path / "plain.h5"
    praxis.generate_dataset(plain, 2000, dof=["SHOULDER", "ELBOW"], seed=3)
    for dtype, ok in (("f4", True), ("i1", False)):
        path = tmp_path / f"{dtype}.h5"
        with h5py.File(plain, "r") as src, h5py.File(path, "w") as dst:
            dst.attrs.update(dict(src.attrs))
            for name, d in src.items():
                dst.create_dataset(name, data=d[...].astype(dtype)).attrs.update(dict(d.attrs))
        p = cli(
            "ik",
            "train",
            "--data",
            path,
            "--out",
            tmp_path / f"run-{dtype}",
            "--epochs",
            1,
            "--eval-targets",
            10,
            check=False,
        )
        if ok:
            assert p.returncode == 0, p.stderr
        else:
            assert p.returncode == 2 and "dataset 'cartesian'" in p.stderr and "float32" in p.stderr, p.stderr


def test_the_docs_numpy_recipe_gives_ik_solves_joints(cli, ik_run, capsys):
    # docs/python.md's "A trained network outside praxis", run as written there: NumPy,
    # safetensors and tomllib (tomli before 3.11) only, a target the 2-DoF arm reaches.
    pytest.importorskip("safetensors")
    import pathlib

    doc = (pathlib.Path(__file__).resolve().parents[2] / "docs" / "python.md").read_text()
    section = doc[doc.index("## A trained network outside praxis") :]
    code = section.split("```python\n", 1)[1].split("```", 1)[0]
    assert "runs/ik-2dof/model" in code
    scope: dict = {}
    exec(code.replace("runs/ik-2dof/model", str(ik_run / "model")), scope)
    target, q = scope["target"], scope["q"]
    out = cli("ik", "solve", "--model", ik_run, *target).stdout
    printed = dict(line.split(" = ") for line in out.splitlines() if " = " in line)
    assert list(printed) == scope["m"]["joints"]
    np.testing.assert_allclose(q, [float(v) for v in printed.values()], atol=5e-6)
    # The target lies in the arm's reach: numeric IK on the same two joints gets there.
    _, converged = praxis.Robot.panda().ik([target], dof="SHOULDER,ELBOW", seed=0)
    assert converged[0]
