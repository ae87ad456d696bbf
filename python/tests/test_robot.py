"""Kinematics on NumPy, checked against the praxis CLI and against finite differences."""

from __future__ import annotations

import numpy as np
import pytest

import praxis


@pytest.fixture(scope="module")
def panda():
    return praxis.Robot.panda()


def test_joint_table(panda):
    assert panda.name == "panda" and panda.dof == 9
    assert panda.joint_names[0] == "panda_joint1"
    assert "SHOULDER" in panda.aliases and "ELBOW" in panda.aliases
    assert panda.limits.shape == (9, 4)
    assert (panda.lower < panda.upper).all()
    mask = panda.dof_mask("SHOULDER,ELBOW")
    assert mask.dtype == np.bool_ and mask.sum() == 2
    np.testing.assert_array_equal(mask, panda.dof_mask(["SHOULDER", "ELBOW"]))
    q = panda.expand([[0.1, -1.0]], ["SHOULDER", "ELBOW"])
    assert q.shape == (1, 9)
    np.testing.assert_array_equal(q[0][mask], [0.1, -1.0])
    np.testing.assert_array_equal(q[0][~mask], panda.rest_pose[~mask])
    assert praxis.Robot.load("pitcher").dof == 3


def cli_floats(text: str) -> np.ndarray:
    return np.array([[float(x) for x in line.split(",")] for line in text.strip().splitlines()])


def test_fk_matches_the_cli(cli, panda, tmp_path):
    rng = np.random.default_rng(0)
    q = rng.uniform(panda.lower, panda.upper, size=(50, 9))
    path = tmp_path / "q.csv"
    np.savetxt(path, q, delimiter=",", fmt="%.17g")
    ref = cli_floats(cli("robot", "fk", "--input", path, "--pose").stdout)
    got = panda.fk(q, pose=True)
    assert got.shape == (50, 7)
    # the CLI prints nine decimals; quaternions may differ in sign
    np.testing.assert_allclose(got[:, :3], ref[:, :3], atol=1e-9)
    dots = np.abs((got[:, 3:] * ref[:, 3:]).sum(axis=1))
    np.testing.assert_allclose(dots, 1.0, atol=1e-8)
    single = panda.fk(q[0])
    assert single.shape == (3,)
    np.testing.assert_array_equal(single, got[0, :3])
    hand = panda.fk(q, link="panda_hand")
    assert not np.allclose(hand, got[:, :3])


def test_jacobian_matches_finite_differences(panda):
    q = panda.rest_pose + 0.1
    j = panda.jacobian(q)
    assert j.shape == (6, 9)
    eps = 1e-6
    for k in range(9):
        dq = np.zeros(9)
        dq[k] = eps
        fd = (panda.fk(q + dq) - panda.fk(q - dq)) / (2 * eps)
        np.testing.assert_allclose(j[:3, k], fd, atol=1e-6)
    assert panda.jacobian(np.stack([q, q])).shape == (2, 6, 9)


def test_ik_matches_the_cli_and_reaches_the_targets(cli, panda):
    target = np.array([0.4, -0.2, 0.3])
    out = cli("robot", "ik", "--target", *target, "--seed", 3).stdout
    ref = np.array(
        [float(x) for x in next(line for line in out.splitlines() if line.startswith("joints: "))[8:].split(",")]
    )
    q, ok = panda.ik(target, seed=3)
    assert ok
    np.testing.assert_allclose(q, ref, atol=5e-7)  # the CLI prints six decimals
    targets = np.array([[0.4, -0.2, 0.3], [0.3, 0.3, 0.5], [2.0, 0.0, 0.0]])
    qs, oks = panda.ik(targets, restarts=3)
    np.testing.assert_array_equal(oks, [True, True, False])
    reached = panda.fk(qs[:2])
    np.testing.assert_allclose(reached, targets[:2], atol=1e-4)
    q2, ok2 = panda.ik(targets[:1], dof="SHOULDER,ELBOW,panda_joint1")
    assert q2.shape == (1, 9)


def test_collision_matches_the_cli(cli, panda):
    rest = panda.rest_pose
    bent = np.array([0, 0, 0, -3.0, 0, 0, 0, 0.04, 0.04])
    assert panda.check_collision(rest) is False
    assert panda.check_collision(bent) is True
    np.testing.assert_array_equal(panda.check_collision(np.stack([rest, bent])), [False, True])
    assert cli("robot", "check", "--joints", ",".join(map(str, bent)), check=False).returncode == 1
    assert any("panda_link3 / panda_hand" in c for c in panda.contacts(bent))


def test_bad_input_raises_value_error(panda, tmp_path):
    with pytest.raises(ValueError, match="9 joints"):
        panda.fk(np.zeros((2, 4)))
    with pytest.raises(ValueError, match="not finite"):
        panda.fk(np.full(9, np.nan))
    with pytest.raises(ValueError, match="link"):
        panda.fk(panda.rest_pose, link="no_such_link")
    with pytest.raises(ValueError, match="NOSE"):
        panda.dof_mask("NOSE")
    with pytest.raises(ValueError, match="tolerance"):
        panda.ik([0.3, 0, 0.4], tolerance=-1)


def test_bad_urdf_names_file_and_line(tmp_path):
    bad = tmp_path / "bad.urdf"
    bad.write_text(
        '<robot name="r">\n  <link name="a"/>\n  <link name="b"/>\n'
        '  <joint name="j" type="revolute">\n    <parent link="a"/>\n    <child link="c"/>\n'
        '    <limit lower="0" upper="1" effort="1" velocity="1"/>\n  </joint>\n</robot>\n'
    )
    with pytest.raises(praxis.UrdfError, match=r"bad\.urdf:4") as e:
        praxis.Robot.from_urdf(bad)
    assert isinstance(e.value, ValueError)
    assert "'c'" in str(e.value)
    with pytest.raises(FileNotFoundError, match="missing"):
        praxis.Robot.from_urdf(tmp_path / "missing.urdf")
    good = tmp_path / "good.urdf"
    good.write_text(
        '<robot name="r">\n  <link name="a"/>\n  <link name="b"/>\n'
        '  <joint name="j" type="revolute">\n    <parent link="a"/>\n    <child link="b"/>\n'
        '    <origin xyz="0 0 1"/>\n    <axis xyz="0 0 1"/>\n'
        '    <limit lower="0" upper="1" effort="1" velocity="1"/>\n  </joint>\n</robot>\n'
    )
    r = praxis.Robot.from_urdf(good)
    assert r.dof == 1
    np.testing.assert_allclose(r.fk([0.5], link="b"), [0, 0, 1])
