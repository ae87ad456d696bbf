#!/usr/bin/env python3
"""Record PyBullet's forward kinematics of its own Franka Panda as a test fixture.

The fixture is the independent reference for praxis's FK of the bundled Panda
(crates/praxis-robot/tests/robot.rs, `fk_matches_pybullet`). Regenerate with:

    python3 -m venv /tmp/pyb && /tmp/pyb/bin/pip install pybullet numpy
    /tmp/pyb/bin/python scripts/pybullet_fk_fixture.py > crates/praxis-robot/tests/fixtures/panda_fk_pybullet.csv

Each row: 9 joint values (7 arm joints in rad, 2 finger joints in m), then for the
frames panda_hand, panda_grasptarget and panda_leftfinger the URDF link frame's world
position (x, y, z) and orientation quaternion (qx, qy, qz, qw), as getLinkState reports
them with computeForwardKinematics=1 after resetJointState of every joint.
"""
import sys

import numpy as np
import pybullet as p
import pybullet_data

LOWER = [-2.9671, -1.8326, -2.9671, -3.1416, -2.9671, -0.0873, -2.9671, 0.0, 0.0]
UPPER = [2.9671, 1.8326, 2.9671, 0.0, 2.9671, 3.8223, 2.9671, 0.04, 0.04]
FRAMES = ["panda_hand", "panda_grasptarget", "panda_leftfinger"]


def main(n=200, seed=20261213):
    p.connect(p.DIRECT)
    p.setAdditionalSearchPath(pybullet_data.getDataPath())
    robot = p.loadURDF("franka_panda/panda.urdf", [0, 0, 0], useFixedBase=True)
    links = {p.getJointInfo(robot, j)[12].decode(): j for j in range(p.getNumJoints(robot))}
    movable = [j for j in range(p.getNumJoints(robot)) if p.getJointInfo(robot, j)[2] != p.JOINT_FIXED]
    assert len(movable) == 9, movable
    rng = np.random.default_rng(seed)
    cols = [f"q{i + 1}" for i in range(9)]
    for f in FRAMES:
        cols += [f"{f}_{c}" for c in ("x", "y", "z", "qx", "qy", "qz", "qw")]
    out = sys.stdout
    out.write(",".join(cols) + "\n")
    rows = [np.zeros(9)] + [rng.uniform(LOWER, UPPER) for _ in range(n - 1)]
    for q in rows:
        for j, v in zip(movable, q):
            p.resetJointState(robot, j, float(v))
        vals = [f"{v:.17g}" for v in q]
        for f in FRAMES:
            st = p.getLinkState(robot, links[f], computeForwardKinematics=1)
            vals += [f"{v:.17g}" for v in list(st[4]) + list(st[5])]
        out.write(",".join(vals) + "\n")


if __name__ == "__main__":
    main()
