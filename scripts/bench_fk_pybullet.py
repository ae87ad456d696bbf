#!/usr/bin/env python3
"""PyBullet's reset-based FK loop on its own Franka Panda: for each random joint vector,
resetJointState of the 9 movable joints, then getLinkState(panda_grasptarget,
computeForwardKinematics=1). This is how the thesis (and panda-gym) computes FK.

Prints and optionally writes {"fk_samples_per_s": ..., "fk_ns_per_sample": ...}.
Run through scripts/bench_fk_pybullet.sh, which also runs praxis and prints the ratio.
"""
import argparse
import json
import time

import numpy as np
import pybullet as p
import pybullet_data

LOWER = [-2.9671, -1.8326, -2.9671, -3.1416, -2.9671, -0.0873, -2.9671, 0.0, 0.0]
UPPER = [2.9671, 1.8326, 2.9671, 0.0, 2.9671, 3.8223, 2.9671, 0.04, 0.04]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, default=20000)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out")
    args = ap.parse_args()
    p.connect(p.DIRECT)
    p.setAdditionalSearchPath(pybullet_data.getDataPath())
    robot = p.loadURDF("franka_panda/panda.urdf", [0, 0, 0], useFixedBase=True)
    joints = [j for j in range(p.getNumJoints(robot)) if p.getJointInfo(robot, j)[2] != p.JOINT_FIXED]
    tip = next(j for j in range(p.getNumJoints(robot)) if p.getJointInfo(robot, j)[12] == b"panda_grasptarget")
    qs = np.random.default_rng(args.seed).uniform(LOWER, UPPER, size=(args.samples, 9)).tolist()
    reset, link_state = p.resetJointState, p.getLinkState
    t = time.perf_counter()
    sink = 0.0
    for q in qs:
        for j, v in zip(joints, q):
            reset(robot, j, v)
        sink += link_state(robot, tip, computeForwardKinematics=1)[4][2]
    dt = time.perf_counter() - t
    fig = {"samples": args.samples, "fk_samples_per_s": args.samples / dt, "fk_ns_per_sample": 1e9 * dt / args.samples}
    print(f"pybullet {p.getAPIVersion()} reset-based FK: {fig['fk_samples_per_s']:.0f} samples/s ({fig['fk_ns_per_sample']:.0f} ns/sample)")
    if args.out:
        with open(args.out, "w") as f:
            json.dump(fig, f, indent=2)


if __name__ == "__main__":
    main()
