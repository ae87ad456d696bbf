#!/usr/bin/env python3
"""Peer side of `scripts/bench_env.sh`: PyBullet's stepSimulation of its Panda at 1/240 s
under position control, and panda-gym's PandaReachJoints-v3 and PandaReachDense-v3 env steps
with random actions.
Prints the figures and optionally writes them as JSON."""
import argparse
import json
import time

import numpy as np


def pybullet_steps(n, seed):
    import pybullet as p
    import pybullet_data

    cid = p.connect(p.DIRECT)
    p.setAdditionalSearchPath(pybullet_data.getDataPath())
    p.setGravity(0, 0, -9.81)
    p.setTimeStep(1.0 / 240.0)
    p.loadURDF("plane.urdf")
    robot = p.loadURDF("franka_panda/panda.urdf", [0, 0, 0], useFixedBase=True)
    joints = [j for j in range(p.getNumJoints(robot)) if p.getJointInfo(robot, j)[2] != p.JOINT_FIXED]
    rest = [0, -0.785, 0, -2.356, 0, 1.571, 0.785, 0.04, 0.04]
    for j, q in zip(joints, rest):
        p.resetJointState(robot, j, q)
    rng = np.random.default_rng(seed)
    targets = rest + rng.uniform(-0.3, 0.3, size=(n // 100 + 1, 9))
    t = time.perf_counter()
    for k in range(n):
        if k % 100 == 0:
            p.setJointMotorControlArray(robot, joints, p.POSITION_CONTROL, targetPositions=targets[k // 100].tolist())
        p.stepSimulation()
    dt = time.perf_counter() - t
    p.disconnect(cid)
    return n / dt


def panda_gym_steps(n, seed, env_id="PandaReachJoints-v3"):
    import gymnasium as gym
    import panda_gym  # noqa: F401  (registers the envs)

    env = gym.make(env_id)
    env.reset(seed=seed)
    env.action_space.seed(seed)
    actions = [env.action_space.sample() for _ in range(n)]
    t = time.perf_counter()
    for a in actions:
        _, _, terminated, truncated, _ = env.step(a)
        if terminated or truncated:
            env.reset()
    dt = time.perf_counter() - t
    env.close()
    return n / dt


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--physics-steps", type=int, default=20000)
    ap.add_argument("--env-steps", type=int, default=2000)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out")
    a = ap.parse_args()
    fig = {
        "pybullet_physics_steps_per_s": pybullet_steps(a.physics_steps, a.seed),
        "panda_gym_reach_joints_steps_per_s": panda_gym_steps(a.env_steps, a.seed),
        "panda_gym_reach_dense_steps_per_s": panda_gym_steps(a.env_steps, a.seed, "PandaReachDense-v3"),
    }
    for k, v in fig.items():
        print(f"  {k:<36} {v:.1f}")
    if a.out:
        with open(a.out, "w") as f:
            json.dump(fig, f, indent=2)


if __name__ == "__main__":
    main()
