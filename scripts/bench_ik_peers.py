#!/usr/bin/env python3
"""The peers of `praxis bench ik`, same machine, same run:

1. PyTorch CPU: one epoch of the thesis network 3-256-128-7 (sigmoid hidden, linear output),
   MSE, Adam(lr 0.01), on the same sample count, batch sizes and thread count.
2. PyBullet: the thesis's reset-based dataset loop (its own Franka Panda): per random
   joint vector of the 7 arm joints, resetJointState, performCollisionDetection +
   getContactPoints (praxis's generator prunes floor and self collisions), getLinkState
   with computeForwardKinematics, appended to a numpy buffer; then written with h5py.

Run through scripts/bench_ik.sh, which also runs praxis and prints the ratios.
"""
import argparse
import json
import os
import time

import numpy as np


def torch_epochs(samples, batches, epochs, threads):
    import torch

    torch.set_num_threads(threads)
    torch.manual_seed(0)
    x = torch.rand(samples, 3) * 2 - 1
    y = torch.rand(samples, 7) * 2 - 1
    out = {}
    for batch in batches:
        net = torch.nn.Sequential(
            torch.nn.Linear(3, 256), torch.nn.Sigmoid(),
            torch.nn.Linear(256, 128), torch.nn.Sigmoid(),
            torch.nn.Linear(128, 7),
        )
        opt = torch.optim.Adam(net.parameters(), lr=0.01)
        loss_fn = torch.nn.MSELoss()
        best = float("inf")
        for _ in range(max(1, epochs)):
            t = time.perf_counter()
            for start in range(0, samples, batch):
                xb, yb = x[start:start + batch], y[start:start + batch]
                opt.zero_grad(set_to_none=True)
                loss = loss_fn(net(xb), yb)
                loss.backward()
                opt.step()
            best = min(best, time.perf_counter() - t)
        out[f"epoch_seconds_batch_{batch}"] = best
        print(f"torch {torch.__version__}, {threads} threads: epoch of {samples} samples, batch {batch}: {best:.3f} s")
    return out


LOWER = [-2.9671, -1.8326, -2.9671, -3.1416, -2.9671, -0.0873, -2.9671]
UPPER = [2.9671, 1.8326, 2.9671, 0.0, 2.9671, 3.8223, 2.9671]


def pybullet_dataset(samples, path):
    import h5py
    import pybullet as p
    import pybullet_data

    p.connect(p.DIRECT)
    p.setAdditionalSearchPath(pybullet_data.getDataPath())
    plane = p.loadURDF("plane.urdf")
    robot = p.loadURDF("franka_panda/panda.urdf", [0, 0, 0], useFixedBase=True,
                       flags=p.URDF_USE_SELF_COLLISION)
    joints = [j for j in range(p.getNumJoints(robot)) if p.getJointInfo(robot, j)[2] != p.JOINT_FIXED][:7]
    tip = next(j for j in range(p.getNumJoints(robot)) if p.getJointInfo(robot, j)[12] == b"panda_grasptarget")
    p.performCollisionDetection()
    allowed = {(c[3], c[4]) for c in p.getContactPoints(bodyA=robot, bodyB=robot)}
    allowed |= {(b, a) for a, b in allowed}
    qs = np.random.default_rng(0).uniform(LOWER, UPPER, size=(samples, 7))
    cart = np.empty((samples, 3))
    kept = 0
    t = time.perf_counter()
    for q in qs:
        for j, v in zip(joints, q):
            p.resetJointState(robot, j, v)
        p.performCollisionDetection()
        # Floor contacts of any link above link 0, and self contacts of pairs that do not
        # already touch at rest (praxis's allowed-contact list plays that role).
        floor = any(c[3] > 0 for c in p.getContactPoints(bodyA=robot, bodyB=plane))
        own = any((c[3], c[4]) not in allowed for c in p.getContactPoints(bodyA=robot, bodyB=robot))
        if floor or own:
            continue
        cart[kept] = p.getLinkState(robot, tip, computeForwardKinematics=1)[4]
        kept += 1
    with h5py.File(path, "w") as f:
        f["cartesian"] = cart[:kept]
        f["joints"] = qs[:kept]
    dt = time.perf_counter() - t
    os.remove(path)
    print(f"pybullet reset-based dataset loop: {samples / dt:.0f} samples/s ({100 * (1 - kept / samples):.1f} % pruned)")
    return {"pybullet_dataset_samples_per_s": samples / dt}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--epoch-samples", type=int, default=200000)
    ap.add_argument("--batches", default="1000,100000")
    ap.add_argument("--epochs", type=int, default=3)
    ap.add_argument("--threads", type=int, default=os.cpu_count())
    ap.add_argument("--dataset-samples", type=int, default=100000)
    ap.add_argument("--out")
    a = ap.parse_args()
    fig = {}
    fig.update(torch_epochs(a.epoch_samples, [int(b) for b in a.batches.split(",")], a.epochs, a.threads))
    fig.update(pybullet_dataset(a.dataset_samples, "/tmp/praxis_bench_pybullet.h5"))
    if a.out:
        with open(a.out, "w") as f:
            json.dump(fig, f, indent=2)


if __name__ == "__main__":
    main()
