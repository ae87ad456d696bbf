#!/usr/bin/env python3
"""Stable-Baselines3 PPO on panda-gym's PandaReachDense-v3 with the thesis's Table 3.1
settings and praxis's `reach` preset shape (4 envs, 256 steps per env per rollout, 10 epochs,
minibatch 64, actor and critic 128-256-256 tanh, log std 0.0), on the CPU with the same
thread count. Stops once the success rate of the last 100 training episodes reaches 0.95 (or
at --max-timesteps) and reports timesteps/s, the timesteps and wall time it took.

Run through scripts/bench_ppo_sb3.sh, which also runs praxis and prints the ratios.
"""
import argparse
import json
import os
import time


def sb3_ppo(make_env, policy, threads, max_timesteps, seed):
    """SB3 PPO with Table 3.1's settings on `make_env()`, stopped once the success rate of the
    last 100 training episodes reaches 0.95: steps/s and the steps and seconds to 95 %."""
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import BaseCallback

    torch.set_num_threads(threads)

    class Stop(BaseCallback):
        def __init__(self):
            super().__init__()
            self.reached = None

        def _on_step(self):
            buf = self.model.ep_success_buffer
            if self.reached is None and len(buf) >= 100 and sum(buf) / len(buf) >= 0.95:
                self.reached = (self.num_timesteps, time.perf_counter() - start)
                return False
            return True

    model = PPO(
        policy, make_env(), learning_rate=3e-4, n_steps=256, batch_size=64, n_epochs=10,
        gamma=0.95, gae_lambda=0.95, clip_range=0.2, vf_coef=0.5, ent_coef=0.0, max_grad_norm=0.5,
        policy_kwargs=dict(net_arch=dict(pi=[128, 256, 256], vf=[128, 256, 256]), log_std_init=0.0),
        device="cpu", seed=seed, verbose=0,
    )
    cb = Stop()
    start = time.perf_counter()
    model.learn(total_timesteps=max_timesteps, callback=cb)
    wall = time.perf_counter() - start
    return {
        "steps": model.num_timesteps,
        "seconds": wall,
        "steps_per_s": model.num_timesteps / wall,
        "timesteps_to_95": cb.reached[0] if cb.reached else None,
        "seconds_to_95": cb.reached[1] if cb.reached else None,
    }


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--max-timesteps", type=int, default=200_000)
    ap.add_argument("--threads", type=int, default=os.cpu_count())
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out")
    a = ap.parse_args()
    import panda_gym  # noqa: F401  (registers the envs)
    import stable_baselines3
    from stable_baselines3.common.env_util import make_vec_env

    r = sb3_ppo(lambda: make_vec_env("PandaReachDense-v3", n_envs=4, seed=a.seed), "MultiInputPolicy",
                a.threads, a.max_timesteps, a.seed)
    fig = {
        "sb3_steps_per_s": r["steps_per_s"],
        "sb3_timesteps_to_95": r["timesteps_to_95"],
        "sb3_seconds_to_95": r["seconds_to_95"],
        "sb3_timesteps": r["steps"],
        "sb3_seconds": r["seconds"],
    }
    print(f"stable-baselines3 {stable_baselines3.__version__} PPO on PandaReachDense-v3: {r['steps']} steps in "
          f"{r['seconds']:.1f} s ({r['steps_per_s']:.0f} steps/s); 95 % success (last 100 episodes) "
          + (f"at {r['timesteps_to_95']} steps, {r['seconds_to_95']:.1f} s" if r["timesteps_to_95"] else "not reached"))
    if a.out:
        with open(a.out, "w") as f:
            json.dump(fig, f, indent=2)


if __name__ == "__main__":
    main()
