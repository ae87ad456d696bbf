#!/usr/bin/env python3
"""sb3-contrib's TQC + Stable-Baselines3's HerReplayBuffer on panda-gym, with RL Baselines3
Zoo's recipes (hyperparams/tqc.yml), on the CPU with the same thread count as praxis:

- `reach`: PandaReach-v3 (sparse), the zoo's PandaReach recipe (VecNormalize with the
  learner's gamma, as the zoo passes it); every --eval-freq steps 100 deterministic episodes
  on a separate env (its observations normalised with the training statistics), the training
  clock paused meanwhile. Reports each evaluation, the steps and training seconds to the first
  >= 0.95, and steps/s.
- `push`: PandaPush-v3 (sparse), the zoo's her-defaults recipe for a short run: steps/s.
- `update`: the per-gradient-step cost of TQC on given shapes (random transitions in a plain
  replay buffer, `model.train`): the NN step without an env.

Run through scripts/bench_her_sb3.sh, which also runs praxis and prints the ratios.
"""

import argparse
import json
import time


def her_kwargs():
    from stable_baselines3 import HerReplayBuffer

    return dict(
        replay_buffer_class=HerReplayBuffer,
        replay_buffer_kwargs=dict(goal_selection_strategy="future", n_sampled_goal=4),
    )


def reach(args):
    import gymnasium as gym
    import numpy as np
    import panda_gym  # noqa: F401
    import torch
    from sb3_contrib import TQC
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    torch.set_num_threads(args.threads)
    env = VecNormalize(DummyVecEnv([lambda: gym.make("PandaReach-v3")]), gamma=0.95)
    eval_env = gym.make("PandaReach-v3")
    evals = []

    class Eval(BaseCallback):
        def __init__(self):
            super().__init__()
            self.train_seconds = 0.0
            self.mark = None

        def _on_training_start(self):
            self.mark = time.perf_counter()

        def _on_step(self):
            if self.num_timesteps % args.eval_freq != 0:
                return True
            self.train_seconds += time.perf_counter() - self.mark
            ok = 0
            for k in range(args.eval_episodes):
                obs, _ = eval_env.reset(seed=1_000_000 + len(evals) * 1000 + k)
                while True:
                    o = env.normalize_obs({key: v[None] for key, v in obs.items()})
                    a, _ = self.model.predict(o, deterministic=True)
                    obs, _, term, trunc, info = eval_env.step(a[0])
                    if term or trunc:
                        ok += bool(info.get("is_success", False))
                        break
            rate = ok / args.eval_episodes
            evals.append(
                {"timesteps": self.num_timesteps, "train_seconds": self.train_seconds, "eval_success_rate": rate}
            )
            print(f"  sb3 {self.num_timesteps} steps, {self.train_seconds:.1f} s: eval success {rate:.2f}", flush=True)
            self.mark = time.perf_counter()
            return not (args.stop_at_95 and rate >= 0.95)

    model = TQC(
        "MultiInputPolicy",
        env,
        buffer_size=1_000_000,
        ent_coef="auto",
        batch_size=256,
        gamma=0.95,
        learning_rate=1e-3,
        learning_starts=1000,
        policy_kwargs=dict(net_arch=[64, 64], n_critics=1),
        device="cpu",
        seed=args.seed,
        verbose=0,
        **her_kwargs(),
    )
    cb = Eval()
    model.learn(total_timesteps=args.max_timesteps, callback=cb)
    first = next((e for e in evals if e["eval_success_rate"] >= 0.95), None)
    return {
        "evals": evals,
        "steps_to_95": first and first["timesteps"],
        "train_seconds_to_95": first and first["train_seconds"],
        "steps": model.num_timesteps,
        "train_seconds": cb.train_seconds,
        "steps_per_s": model.num_timesteps / max(cb.train_seconds, 1e-9),
        "numpy": np.__version__,
    }


def push(args):
    import gymnasium as gym
    import panda_gym  # noqa: F401
    import torch
    from sb3_contrib import TQC

    torch.set_num_threads(args.threads)
    model = TQC(
        "MultiInputPolicy",
        gym.make("PandaPush-v3"),
        buffer_size=1_000_000,
        batch_size=2048,
        gamma=0.95,
        learning_rate=1e-3,
        tau=0.05,
        policy_kwargs=dict(net_arch=[512, 512, 512], n_critics=2),
        device="cpu",
        seed=args.seed,
        verbose=0,
        **her_kwargs(),
    )
    start = time.perf_counter()
    model.learn(total_timesteps=args.timesteps)
    wall = time.perf_counter() - start
    return {"steps": model.num_timesteps, "seconds": wall, "steps_per_s": model.num_timesteps / wall}


def update(args):
    import gymnasium as gym
    import numpy as np
    import torch
    from sb3_contrib import TQC

    torch.set_num_threads(args.threads)

    class Shapes(gym.Env):
        observation_space = gym.spaces.Box(-1.0, 1.0, (args.obs_dim,), np.float32)
        action_space = gym.spaces.Box(-1.0, 1.0, (args.act_dim,), np.float32)

    rows = []
    for batch in args.batch_size:
        model = TQC(
            "MlpPolicy",
            Shapes(),
            buffer_size=10_000,
            batch_size=batch,
            policy_kwargs=dict(net_arch=args.hidden, n_critics=args.n_critics),
            device="cpu",
            seed=0,
            verbose=0,
        )
        from stable_baselines3.common.logger import configure

        model.set_logger(configure(None, []))
        rng = np.random.default_rng(0)
        for _ in range(max(batch, 2048)):
            model.replay_buffer.add(
                rng.uniform(-1, 1, (1, args.obs_dim)).astype(np.float32),
                rng.uniform(-1, 1, (1, args.obs_dim)).astype(np.float32),
                rng.uniform(-1, 1, (1, args.act_dim)).astype(np.float32),
                rng.uniform(-1, 0, (1,)).astype(np.float32),
                np.zeros(1),
                [{}],
            )
        model.train(gradient_steps=2, batch_size=batch)
        start = time.perf_counter()
        model.train(gradient_steps=args.updates, batch_size=batch)
        per = (time.perf_counter() - start) / args.updates
        print(f"  sb3 batch {batch}: {per * 1e3:.2f} ms per gradient step", flush=True)
        rows.append({"batch_size": batch, "seconds_per_update": per})
    return {"rows": rows, "torch": torch.__version__}


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("what", choices=["reach", "push", "update"])
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--max-timesteps", type=int, default=20_000)
    p.add_argument("--eval-freq", type=int, default=1000)
    p.add_argument("--eval-episodes", type=int, default=100)
    p.add_argument("--stop-at-95", action="store_true")
    p.add_argument("--timesteps", type=int, default=300)
    p.add_argument("--obs-dim", type=int, default=25)
    p.add_argument("--act-dim", type=int, default=4)
    p.add_argument("--hidden", type=lambda s: [int(x) for x in s.split(",")], default=[512, 512, 512])
    p.add_argument("--n-critics", type=int, default=2)
    p.add_argument("--batch-size", type=lambda s: [int(x) for x in s.split(",")], default=[256, 2048])
    p.add_argument("--updates", type=int, default=10)
    p.add_argument("--out", required=True)
    args = p.parse_args()
    result = {"reach": reach, "push": push, "update": update}[args.what](args)
    with open(args.out, "w") as f:
        json.dump(result, f, indent=2)


if __name__ == "__main__":
    main()
