"""Replay the same action sequences in panda-gym's PandaReachDense-v3 and in praxis's
PandaReach-v0 and print the per-step deviation of the end effector.

Sequences (each 50 steps from the neutral pose, the goal fixed per sequence):
  constant-x     a = (1, 0, 0) every step
  constant-down  a = (0, 0, -1): into the z >= 0 clip of the target
  small          a = (0.2, -0.1, 0.1): small steps (the motors' response differs by size)
  random         seeded uniform actions in [-1, 1]^3 (seed 7; --seeds N adds random-1 … random-N)
  p-gain-1       a = clip(1.0 (goal - ee) / 0.05): a proportional controller
  p-gain-0.3     the same at gain 0.3

Open loop, the actions panda-gym's run produced are fed to praxis (the per-step deviation is
the trajectory difference); closed loop, each env runs the controller on its own
observations (the returns are compared). `--record DIR` writes panda-gym's trajectories as
the CSV fixtures `crates/praxis-env/tests/` replays. Needs panda-gym and the praxis package
(scripts/bench_panda_gym_replay.sh installs both into target/bench-python-venv).
"""

import argparse
import csv
import json
import os
import sys

import numpy as np

STEPS = 50
GOAL = np.array([0.08, -0.06, 0.12])
TABLE_CONTACT_Z = 0.006  # the grasp point this low: the fingertips touch panda-gym's table


def controller(name):
    rng = np.random.default_rng(7)
    if name == "constant-x":
        return lambda obs: np.array([1.0, 0.0, 0.0])
    if name == "constant-down":
        return lambda obs: np.array([0.0, 0.0, -1.0])
    if name == "small":
        return lambda obs: np.array([0.2, -0.1, 0.1])
    if name == "random":
        return lambda obs: rng.uniform(-1.0, 1.0, 3)
    if name.startswith("random-"):
        other = np.random.default_rng(int(name.removeprefix("random-")))
        return lambda obs: other.uniform(-1.0, 1.0, 3)
    if name.startswith("p-gain-"):
        k = float(name.removeprefix("p-gain-"))
        return lambda obs: np.clip(k * (obs[6:9] - obs[0:3]) / 0.05, -1.0, 1.0)
    raise ValueError(name)


NAMES = ["constant-x", "constant-down", "small", "random", "p-gain-1", "p-gain-0.3"]


def panda_gym_env():
    import gymnasium as gym
    import panda_gym  # noqa: F401  (registers the ids)

    env = gym.make("PandaReachDense-v3").unwrapped
    return env


def run_panda_gym(env, name, actions=None):
    env.reset(seed=0)
    env.task.goal = GOAL.copy()
    obs = np.concatenate([env.robot.get_obs(), GOAL])
    ctl = controller(name)
    ee, acts, rewards = [obs[0:3].copy()], [], []
    for t in range(STEPS):
        a = ctl(obs) if actions is None else actions[t]
        acts.append(np.asarray(a, float))
        o, r, _, _, _ = env.step(np.asarray(a, np.float32))
        obs = np.concatenate([o["observation"], o["desired_goal"]])
        ee.append(obs[0:3].copy())
        rewards.append(float(r))
    return np.array(ee), np.array(acts), np.array(rewards)


def run_praxis(name, actions=None):
    import gymnasium as gym
    import praxis  # noqa: F401  (registers the praxis/ ids)

    env = gym.make("praxis/PandaReach-v0", terminate_on_success=False).unwrapped
    obs, _ = env.reset(seed=0, options={"target": GOAL.tolist()})
    ctl = controller(name)
    ee, acts, rewards = [obs[0:3].copy()], [], []
    for t in range(STEPS):
        a = ctl(obs) if actions is None else actions[t]
        acts.append(np.asarray(a, float))
        obs, r, _, _, _ = env.step(np.asarray(a, float))
        ee.append(obs[0:3].copy())
        rewards.append(float(r))
    return np.array(ee), np.array(acts), np.array(rewards)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--record", help="write panda-gym's trajectories as CSV fixtures here")
    ap.add_argument("--out", default="target/bench/panda_gym_replay.json")
    ap.add_argument("--seeds", type=int, default=0, help="also replay random sequences of seeds 1..N")
    args = ap.parse_args()
    pg = panda_gym_env()
    results = {}
    for name in NAMES + [f"random-{k}" for k in range(1, args.seeds + 1)]:
        ee_pg, acts, rew_pg = run_panda_gym(pg, name)
        if args.record and name in NAMES:
            os.makedirs(args.record, exist_ok=True)
            with open(os.path.join(args.record, f"{name}.csv"), "w", newline="") as f:
                w = csv.writer(f)
                w.writerow(["step", "a0", "a1", "a2", "x", "y", "z", "reward", "goal_x", "goal_y", "goal_z"])
                for t in range(STEPS + 1):
                    a = acts[t - 1] if t > 0 else [0.0, 0.0, 0.0]
                    r = rew_pg[t - 1] if t > 0 else 0.0
                    w.writerow([t, *map(float, a), *map(float, ee_pg[t]), float(r), *map(float, GOAL)])
        ee_px, _, _ = run_praxis(name, actions=acts)
        dev = np.linalg.norm(ee_px - ee_pg, axis=1)
        # panda-gym's table top is at z = 0, where the target's z is clipped: a gripper driven
        # onto it rests with the grasp point ~4 mm above it. praxis models the fingertips'
        # soft contact with it; the steps before the first contact are reported apart.
        on_table = [t for t in range(STEPS + 1) if ee_pg[t][2] < TABLE_CONTACT_Z]
        until = on_table[0] if on_table else STEPS + 1
        ee_cl, _, rew_cl = run_praxis(name)
        results[name] = {
            "steps_before_table": until - 1,
            "max_mm_before_table": float(dev[:until].max() * 1000),
            "open_loop_max_mm": float(dev.max() * 1000),
            "open_loop_mean_mm": float(dev.mean() * 1000),
            "deviation_mm_at": {str(t): float(dev[t] * 1000) for t in (1, 5, 10, 20, 50)},
            "closed_loop_return_panda_gym": float(rew_pg.sum()),
            "closed_loop_return_praxis": float(rew_cl.sum()),
            "distance_to_goal_m_at_5_10_20_panda_gym": [float(np.linalg.norm(ee_pg[t] - GOAL)) for t in (5, 10, 20)],
            "distance_to_goal_m_at_5_10_20_praxis": [float(np.linalg.norm(ee_cl[t] - GOAL)) for t in (5, 10, 20)],
        }
    print("per-step end-effector deviation, open loop (mm); return of the closed loop")
    print(f"{'sequence':<14} {'no contact':>10} {'max there':>9} {'max all':>8} {'@5':>6} {'@20':>6} {'@50':>6}   return panda-gym / praxis")
    for name, r in results.items():
        d = r["deviation_mm_at"]
        print(f"{name:<14} {r['steps_before_table']:>10} {r['max_mm_before_table']:>9.3f} {r['open_loop_max_mm']:>8.2f} {d['5']:>6.2f} {d['20']:>6.2f} {d['50']:>6.2f}"
              f"   {r['closed_loop_return_panda_gym']:.3f} / {r['closed_loop_return_praxis']:.3f}")
    os.makedirs(os.path.dirname(args.out) or ".", exist_ok=True)
    with open(args.out, "w") as f:
        json.dump(results, f, indent=2)
    worst = max(r["open_loop_max_mm"] for r in results.values())
    before = max(r["max_mm_before_table"] for r in results.values())
    within = sum(1 for r in results.values() if r["open_loop_max_mm"] <= 5.0)
    print(f"worst per-step deviation: {worst:.3f} mm over all {STEPS} steps, {before:.3f} mm before a "
          f"sequence's first contact with the table; {within} of {len(results)} sequences within "
          f"5 mm at every step (target <= 5 mm)")
    return 0 if worst <= 5.0 else 1


if __name__ == "__main__":
    sys.exit(main())
