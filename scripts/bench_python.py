#!/usr/bin/env python3
"""praxis from Python against panda-gym, side by side in one run (scripts/bench_python.sh):

1. a Python loop of random actions: praxis/PandaReach-v0 vs panda-gym's PandaReachDense-v3;
2. 16 envs: praxis's native vector env vs Gymnasium's AsyncVectorEnv of 16 panda-gym envs;
3. Stable-Baselines3 PPO with Table 3.1's settings (4 envs, 256 steps, minibatch 64,
   10 epochs, 128-256-256 tanh, log std 0) on praxis (praxis.sb3.make_vec_env) vs on
   panda-gym (SB3's make_vec_env): steps/s, and steps and wall time until the success rate
   of the last 100 training episodes reaches 95 %; with --busy-core the same again while
   another process keeps the last core busy, with the defaults and with docs/python.md's
   advice (torch.set_num_threads(1), the vector env's threads=1).

Prints each figure and ratio and writes them as JSON (--out).
"""
import argparse
import json
import os
import subprocess
import sys
import time

import gymnasium as gym
import numpy as np

from bench_ppo_sb3 import sb3_ppo  # the SB3 run both comparisons share (this folder)


def loop(env, steps, seed):
    env.reset(seed=seed)
    env.action_space.seed(seed)
    t = time.perf_counter()
    for _ in range(steps):
        _, _, te, tr, _ = env.step(env.action_space.sample())
        if te or tr:
            env.reset()
    return steps / (time.perf_counter() - t)


def drawn_loop(env, steps, seed):
    """Steps/s of env.step alone: the actions drawn beforehand from the action space (the
    same distribution as `loop`'s), so Gymnasium's sampler is not timed."""
    env.action_space.seed(seed)
    actions = [env.action_space.sample() for _ in range(min(steps, 2000))]
    env.reset(seed=seed)
    t = time.perf_counter()
    for i in range(steps):
        _, _, te, tr, _ = env.step(actions[i % len(actions)])
        if te or tr:
            env.reset()
    return steps / (time.perf_counter() - t)


def sample_us(space, n=5000):
    """Microseconds of one Gymnasium Box.sample() (what a random-action loop pays per step,
    on praxis and panda-gym alike)."""
    space.seed(0)
    t = time.perf_counter()
    for _ in range(n):
        space.sample()
    return 1e6 * (time.perf_counter() - t) / n


def vector_loop(envs, steps, seed):
    envs.reset(seed=seed)
    envs.action_space.seed(seed)
    t = time.perf_counter()
    for _ in range(steps):
        envs.step(envs.action_space.sample())
    return steps * envs.num_envs / (time.perf_counter() - t)


def ppo_side_by_side(a, torch_threads, env_threads, prefix):
    """SB3 PPO on praxis and on panda-gym, one after the other; the figures under `prefix`."""
    from stable_baselines3.common.env_util import make_vec_env

    import praxis.sb3

    fig = {}
    mine = sb3_ppo(lambda: praxis.sb3.make_vec_env("PandaReach-v0", n_envs=4, seed=a.seed, threads=env_threads),
                   "MlpPolicy", torch_threads, a.ppo_timesteps, a.seed)
    theirs = sb3_ppo(lambda: make_vec_env("PandaReachDense-v3", n_envs=4, seed=a.seed),
                     "MultiInputPolicy", torch_threads, a.ppo_timesteps, a.seed)
    fig[f"{prefix}sb3_on_praxis"] = mine
    fig[f"{prefix}sb3_on_panda_gym"] = theirs
    for name, r in (("praxis", mine), ("panda-gym", theirs)):
        to95 = (f"{r['timesteps_to_95']} steps, {r['seconds_to_95']:.1f} s" if r["timesteps_to_95"]
                else "not reached")
        print(f"SB3 PPO on {name}: {r['steps_per_s']:.0f} steps/s; 95 % success: {to95}")
    fig[f"{prefix}ppo_steps_per_s_ratio"] = mine["steps_per_s"] / theirs["steps_per_s"]
    print(f"  steps/s ratio {fig[f'{prefix}ppo_steps_per_s_ratio']:.1f}x")
    if mine["seconds_to_95"] and theirs["seconds_to_95"]:
        fig[f"{prefix}ppo_wall_time_ratio"] = theirs["seconds_to_95"] / mine["seconds_to_95"]
        print(f"  wall time to 95 % ratio {fig[f'{prefix}ppo_wall_time_ratio']:.1f}x (target >= 2x)")
    return fig


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=5000, help="env steps per single-env loop")
    ap.add_argument("--vector-steps", type=int, default=2000, help="vector steps (× 16 envs)")
    ap.add_argument("--ppo-timesteps", type=int, default=100_000, help="PPO cap (0: skip PPO)")
    ap.add_argument("--rust-sps", type=float, help="praxis env bench's PandaReach-v0 steps/s")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--busy-core", action="store_true",
                    help="also run the PPO comparison with another process busy on the last core")
    ap.add_argument("--out")
    a = ap.parse_args()
    import panda_gym  # noqa: F401  (registers its envs)

    import praxis
    import praxis.sb3

    fig = {}
    fig["praxis_python_steps_per_s"] = loop(gym.make("praxis/PandaReach-v0"), a.steps, a.seed)
    fig["panda_gym_steps_per_s"] = loop(gym.make("PandaReachDense-v3"), a.steps // 5, a.seed)
    fig["single_ratio"] = fig["praxis_python_steps_per_s"] / fig["panda_gym_steps_per_s"]
    print(f"single env, Python loop of random actions: praxis/PandaReach-v0 {fig['praxis_python_steps_per_s']:.0f} "
          f"steps/s, panda-gym PandaReachDense-v3 {fig['panda_gym_steps_per_s']:.0f} steps/s: "
          f"{fig['single_ratio']:.1f}x (target >= 10x)")
    space = gym.make("praxis/PandaReach-v0").action_space
    fig["action_sample_us"] = sample_us(space)
    fig["gymnasium_box_sample_us"] = sample_us(gym.spaces.Box(space.low, space.high, dtype=space.dtype))
    fig["praxis_python_drawn_steps_per_s"] = drawn_loop(gym.make("praxis/PandaReach-v0"), a.steps, a.seed)
    # praxis's own cost per step from Python (the PyO3 call, the arrays and the info dict,
    # Gymnasium's TimeLimit/OrderEnforcing/PassiveEnvChecker), on an env whose Rust step is
    # a fraction of a microsecond; and the same with the Rust step subtracted directly.
    raw = praxis._praxis.Env("PointReach-v0", {})
    point = gym.make("praxis/PointReach-v0")
    fig["binding_us_per_step"] = 1e6 / drawn_loop(point, 20 * a.steps, a.seed)
    raw.reset(a.seed, None)
    zero = np.zeros(2)
    t = time.perf_counter()
    for i in range(20 * a.steps):
        _, _, te, tr, _ = raw.step(zero)
        if te or tr or i % 50 == 49:
            raw.reset(None, None)
    fig["raw_call_us_per_step"] = 1e6 * (time.perf_counter() - t) / (20 * a.steps)
    print(f"  action_space.sample(): {fig['action_sample_us']:.1f} us a call (praxis's BoundedBox; Gymnasium's Box, "
          f"which panda-gym's loop pays: {fig['gymnasium_box_sample_us']:.1f} us); env.step alone (actions drawn "
          f"first): {fig['praxis_python_drawn_steps_per_s']:.0f} steps/s")
    print(f"  praxis's Python cost per step (gym.make's PointReach-v0, whose Rust step is < 1 us): "
          f"{fig['binding_us_per_step']:.2f} us, of which the bare native call {fig['raw_call_us_per_step']:.2f} us "
          f"(target <= 10 us)")
    if a.rust_sps:
        over = 1e6 / fig["praxis_python_drawn_steps_per_s"] - 1e6 / a.rust_sps
        fig["rust_steps_per_s"] = a.rust_sps
        fig["python_overhead_us_per_step"] = over
        print(f"  the same env from Rust (praxis env bench): {a.rust_sps:.0f} steps/s; "
              f"PandaReach-v0 from Python, actions drawn first: {over:.1f} us per step over it")

    native = gym.make_vec("praxis/PandaReach-v0", num_envs=16, vectorization_mode="vector_entry_point")
    fig["praxis_vector16_steps_per_s"] = vector_loop(native, a.vector_steps, a.seed)
    native.close()
    peer = gym.vector.AsyncVectorEnv([lambda: gym.make("PandaReachDense-v3") for _ in range(16)])
    fig["panda_gym_async16_steps_per_s"] = vector_loop(peer, max(a.vector_steps // 10, 50), a.seed)
    peer.close()
    fig["vector_ratio"] = fig["praxis_vector16_steps_per_s"] / fig["panda_gym_async16_steps_per_s"]
    print(f"16 envs: praxis native vector env {fig['praxis_vector16_steps_per_s']:.0f} steps/s, "
          f"AsyncVectorEnv of panda-gym {fig['panda_gym_async16_steps_per_s']:.0f} steps/s: "
          f"{fig['vector_ratio']:.1f}x (target >= 20x)")

    if a.ppo_timesteps > 0:
        fig.update(ppo_side_by_side(a, os.cpu_count(), None, ""))
    if a.busy_core and a.ppo_timesteps > 0:
        # Another process keeps the last core busy throughout; first the defaults (PyTorch
        # on every core, praxis on rayon's global pool), then docs/python.md's advice
        # (torch.set_num_threads(1), the vector env on one thread of its own).
        core = (os.cpu_count() or 1) - 1
        spinner = subprocess.Popen([sys.executable, "-c", "while True: pass"])
        try:
            os.sched_setaffinity(spinner.pid, {core})
            print(f"== with another process busy on core {core}")
            fig.update(ppo_side_by_side(a, os.cpu_count(), None, "busy_"))
            print("== the same, torch.set_num_threads(1) and threads=1")
            fig.update(ppo_side_by_side(a, 1, 1, "busy_advice_"))
        finally:
            spinner.kill()
            spinner.wait()
    if a.out:
        with open(a.out, "w") as f:
            json.dump(fig, f, indent=2)


if __name__ == "__main__":
    main()
