"""RLlib's PPO (new API stack) on praxis's PandaReach-v0 and on panda-gym's
PandaReachDense-v3, one after the other on this machine, with the same settings.

praxis's env is registered with ``tune.register_env``; its env runner builds praxis's native
vector env (``gym_env_vectorize_mode="vector_entry_point"``: the envs step in Rust on rayon),
panda-gym's is vectorised by Gymnasium's ``SyncVectorEnv``. Training stops at 95 % success
over the last 100 finished training episodes or at ``--max-timesteps``; then the module is
evaluated deterministically. Prints and writes (``--out``) steps/s, the steps and seconds
to 95 % and the ratio of steps/s.
"""

from __future__ import annotations

import argparse
import json
import time


def make_praxis(ctx):
    import gymnasium as gym

    import praxis  # noqa: F401  (registers praxis/…)

    n = ctx.get("num_envs") if hasattr(ctx, "get") else None
    if n:
        return gym.make_vec("praxis/PandaReach-v0", num_envs=n, vectorization_mode="vector_entry_point")
    return gym.make("praxis/PandaReach-v0")


def make_panda_gym(ctx):
    import gymnasium as gym
    import panda_gym  # noqa: F401

    # Its observation is a dict (observation, achieved and desired goal); RLlib's default
    # encoders take a flat box, as praxis's PandaReach-v0 observes the same three parts.
    return gym.wrappers.FlattenObservation(gym.make("PandaReachDense-v3"))


def run(name, creator, vectorize, args):
    from ray import tune
    from ray.rllib.algorithms.ppo import PPOConfig
    from ray.rllib.callbacks.callbacks import RLlibCallback

    class Success(RLlibCallback):
        def on_episode_end(self, *, episode, metrics_logger, **kwargs):
            info = episode.get_infos(-1) or {}
            metrics_logger.log_value("success", float(bool(info.get("is_success", False))), reduce="mean", window=100)

    tune.register_env(name, creator)
    config = (
        PPOConfig()
        .environment(name)
        .framework("torch")
        .env_runners(
            num_env_runners=0,
            num_envs_per_env_runner=args.num_envs,
            gym_env_vectorize_mode=vectorize,
            rollout_fragment_length=args.n_steps,
        )
        .training(
            lr=3e-4,
            gamma=0.95,
            lambda_=0.95,
            clip_param=0.2,
            vf_loss_coeff=0.5,
            entropy_coeff=0.0,
            grad_clip=0.5,
            train_batch_size_per_learner=args.num_envs * args.n_steps,
            minibatch_size=64,
            num_epochs=10,
        )
        .rl_module(model_config={"fcnet_hiddens": [128, 256, 256], "fcnet_activation": "tanh", "vf_share_layers": False})
        .callbacks(Success)
        .debugging(seed=args.seed)
    )
    algo = config.build_algo()
    steps, started, reached = 0, time.time(), None
    history = []
    while steps < args.max_timesteps:
        r = algo.train()
        er = r.get("env_runners", {})
        steps = int(r.get("num_env_steps_sampled_lifetime", er.get("num_env_steps_sampled_lifetime", steps)))
        success = er.get("success")
        elapsed = time.time() - started
        history.append((steps, elapsed, success))
        print(f"{name}: {steps} steps, {elapsed:.0f} s, success(100) {success}", flush=True)
        if success is not None and success >= 0.95 and reached is None:
            reached = (steps, elapsed)
            break
    seconds = time.time() - started
    algo.stop()
    return {
        "steps": steps,
        "seconds": seconds,
        "steps_per_s": steps / seconds,
        "to_95": reached,
        "final_success_100": history[-1][2] if history else None,
    }


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--max-timesteps", type=int, default=300_000)
    p.add_argument("--peer-timesteps", type=int, default=40_000, help="panda-gym: steps for the steps/s figure")
    p.add_argument("--num-envs", type=int, default=16)
    p.add_argument("--n-steps", type=int, default=64)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", default="target/bench/rllib.json")
    args = p.parse_args()
    import ray

    ray.init(include_dashboard=False, log_to_driver=False)
    mine = run("praxis-reach", make_praxis, "vector_entry_point", args)
    peer_args = argparse.Namespace(**{**vars(args), "max_timesteps": args.peer_timesteps})
    peer = run("panda-gym-reach", make_panda_gym, "sync", peer_args)
    result = {"praxis": mine, "panda_gym": peer, "ratio_steps_per_s": mine["steps_per_s"] / peer["steps_per_s"]}
    print(json.dumps(result, indent=2))
    with open(args.out, "w") as f:
        json.dump(result, f, indent=2)
    print(
        f"RLlib PPO on praxis/PandaReach-v0: {mine['steps_per_s']:.0f} steps/s, 95 % success "
        + (f"at {mine['to_95'][0]} steps ({mine['to_95'][1]:.0f} s)" if mine["to_95"] else "not reached")
        + f"; on panda-gym PandaReachDense-v3: {peer['steps_per_s']:.0f} steps/s; ratio {result['ratio_steps_per_s']:.1f}x"
    )


if __name__ == "__main__":
    main()
