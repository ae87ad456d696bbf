#!/usr/bin/env python3
"""Peer side of `scripts/bench_tasks.sh`: env steps/s of panda-gym's six tasks
(random actions, one process), and from Python the same tasks of praxis — one env through
`gymnasium.make`, and 16 in praxis's native vector env against 16 panda-gym envs in
Gymnasium's `AsyncVectorEnv`. Prints the figures and writes them as JSON."""
import argparse
import json
import time

import gymnasium as gym
import numpy as np

# The same env loop as scripts/bench_env.sh's peers, for any registered id.
from bench_env_peers import panda_gym_steps


def vector(envs, n, seed):
    envs.reset(seed=seed)
    envs.action_space.seed(seed)
    actions = [envs.action_space.sample() for _ in range(n)]
    t = time.perf_counter()
    for a in actions:
        envs.step(a)
    dt = time.perf_counter() - t
    envs.close()
    return n * envs.num_envs / dt


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--env-steps", type=int, default=2000)
    ap.add_argument("--vector-steps", type=int, default=200)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out")
    a = ap.parse_args()
    import panda_gym  # noqa: F401  (registers the envs)
    import praxis

    fig = {}
    from panda_gym_grasp import ensure_flip_texture

    ensure_flip_texture()  # panda-gym 3.0.7's wheel lacks Flip's texture file
    for task in ["PandaReach-v3", "PandaPush-v3", "PandaSlide-v3", "PandaPickAndPlace-v3", "PandaStack-v3", "PandaFlip-v3"]:
        fig[f"panda_gym {task}"] = panda_gym_steps(a.env_steps, a.seed, task)
        fig[f"praxis python {task}"] = panda_gym_steps(a.env_steps, a.seed, f"praxis/{task}")
    fig["panda_gym AsyncVectorEnv(16) PandaPush-v3"] = vector(
        gym.vector.AsyncVectorEnv([lambda: gym.make("PandaPush-v3") for _ in range(16)]), a.vector_steps, a.seed
    )
    fig["praxis native vector(16) PandaPush-v3"] = vector(
        praxis.PraxisVectorEnv("PandaPush-v3", num_envs=16), a.vector_steps, a.seed
    )
    for k, v in fig.items():
        print(f"  {k:<44} {v:.1f}")
    if a.out:
        with open(a.out, "w") as f:
            json.dump(fig, f, indent=2)


if __name__ == "__main__":
    np.set_printoptions(precision=3)
    main()
