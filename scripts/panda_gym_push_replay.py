"""panda-gym's PandaPush-v3 and PandaSlide-v3 against praxis's, step by step and in
statistics.

Replay: scripted closed-loop runs in panda-gym (each 50 steps from the neutral pose, the
object and the goal placed), their actions fed open loop to praxis; per step the object's
and the end effector's deviation (the targets: <= 1 cm and <= 5 mm). Sequences:
  push-straight  the gripper behind the cube, then through its centre towards the goal
  push-oblique   the same along a line 1 cm off the centre (the cube turns)
  push-lose      a push that stops after 3 steps of contact, the cube sliding on alone
  slide-flick    Slide's puck struck once at speed towards a goal beyond reach

Statistics: the same scripted pusher on both simulators over seeds 0..N-1 (each env's own
goal and object sampling), success rates compared (target: within 5 points).

`--record DIR` writes the replay trajectories and the statistics as the fixtures
`crates/praxis-env/tests/panda_gym_push.rs` replays. Needs panda-gym and the praxis package
(scripts/bench_panda_gym_push.sh installs both into target/bench-venv).
"""

import argparse
import csv
import json
import os
import sys

import numpy as np

STEPS = 50


def toward(ee, to, gain=1.0):
    return np.clip(gain * (np.asarray(to) - ee) / 0.05, -1.0, 1.0)


def pusher(aim, offset=0.0, contact_steps=None, speed=1.0):
    """A scripted pusher on the observation: above a point 5 cm behind the object (opposite
    the aim), down to its centre height, then through it towards the aim (a line `offset`
    beside the centre); `contact_steps` stops pushing that many steps after the gripper
    reached the object's line."""
    state = {"pushing": 0}

    def act(obs):
        ee, obj = obs[:3], obs[6:9]
        d = np.asarray(aim[:2]) - obj[:2]
        u = d / max(np.linalg.norm(d), 1e-9)
        side = np.array([-u[1], u[0]]) * offset
        behind = obj[:2] - 0.05 * u + side
        along = np.dot(obj[:2] - ee[:2], u)
        across = abs(np.dot(obj[:2] + side - ee[:2], np.array([-u[1], u[0]])))
        if state["pushing"] or (along > 0.03 and across < 0.01 and ee[2] < 0.03):
            state["pushing"] += 1
            if contact_steps is not None and state["pushing"] > contact_steps:
                return np.zeros(3)
            goal = np.array([*(np.asarray(aim[:2]) + 0.02 * u + side), 0.02])
            return toward(ee, goal, speed)
        if np.linalg.norm(ee[:2] - behind) < 0.01:
            return toward(ee, [*behind, 0.02])
        return toward(ee, [*behind, 0.06])

    return act


SEQUENCES = {
    # name: (task, object, goal, controller)
    "push-straight": ("PandaPush-v3", [-0.05, 0.0, 0.02], [0.1, 0.0, 0.02], lambda: pusher([0.1, 0.0], speed=0.3)),
    "push-oblique": (
        "PandaPush-v3",
        [-0.05, 0.05, 0.02],
        [0.1, -0.05, 0.02],
        lambda: pusher([0.1, -0.05], offset=0.01, speed=0.3),
    ),
    "push-lose": (
        "PandaPush-v3",
        [-0.05, 0.0, 0.02],
        [0.12, 0.0, 0.02],
        lambda: pusher([0.12, 0.0], contact_steps=4, speed=0.6),
    ),
    "slide-flick": ("PandaSlide-v3", [-0.05, 0.0, 0.03], [0.4, 0.0, 0.03], lambda: pusher([0.4, 0.0], contact_steps=2)),
}


def flat(o):
    return np.concatenate([o["observation"], o["achieved_goal"], o["desired_goal"]]).astype(float)


def run_panda_gym(task, obj, goal, ctl, actions=None):
    import gymnasium as gym
    import panda_gym  # noqa: F401

    env = gym.make(task).unwrapped
    env.reset(seed=0)
    env.task.goal = np.array(goal, float)
    env.sim.set_base_pose("object", np.array(obj, float), np.array([0.0, 0.0, 0.0, 1.0]))
    env.sim.set_base_pose("target", np.array(goal, float), np.array([0.0, 0.0, 0.0, 1.0]))
    obs = flat(env._get_obs())
    rows, acts = [obs], []
    for t in range(STEPS):
        a = ctl(obs) if actions is None else actions[t]
        acts.append(np.asarray(a, float))
        o, _, terminated, _, _ = env.step(np.asarray(a, np.float32))
        obs = flat(o)
        rows.append(obs)
        if terminated:
            break
    env.close()
    return np.array(rows), np.array(acts)


def run_praxis(task, obj, goal, ctl, actions=None):
    import gymnasium as gym
    import praxis  # noqa: F401

    env = gym.make(f"praxis/{task}").unwrapped
    o, _ = env.reset(seed=0, options={"target": goal, "object": obj})
    obs = flat(o)
    rows = [obs]
    n = STEPS if actions is None else len(actions)
    for t in range(n):
        a = ctl(obs) if actions is None else actions[t]
        o, _, terminated, _, _ = env.step(np.asarray(a, float))
        obs = flat(o)
        rows.append(obs)
        if terminated:
            break
    return np.array(rows)


def success_rate(make, seeds):
    wins = 0
    for s in seeds:
        env = make()
        o, _ = env.reset(seed=s)
        obs = flat(o)
        ctl = pusher(obs[-3:-1])
        for _ in range(STEPS):
            o, _, terminated, truncated, info = env.step(np.asarray(ctl(obs), np.float32))
            obs = flat(o)
            if terminated or truncated:
                break
        wins += bool(info["is_success"])
        env.close()
    return wins / len(seeds)


def write_results(out, record, results, stats):
    """The figures as JSON at `out`; with `record`, the statistics as its fixture too."""
    os.makedirs(os.path.dirname(out) or ".", exist_ok=True)
    with open(out, "w") as f:
        json.dump({"replay": results, "statistics": stats}, f, indent=2)
    if record:
        with open(os.path.join(record, "statistics.json"), "w") as f:
            json.dump(stats, f, indent=2)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--record", help="write the fixtures here")
    ap.add_argument("--seeds", type=int, default=200)
    ap.add_argument("--out", default="target/bench/panda_gym_push_replay.json")
    args = ap.parse_args()
    import gymnasium as gym
    import panda_gym  # noqa: F401
    import praxis  # noqa: F401

    results = {}
    for name, (task, obj, goal, make_ctl) in SEQUENCES.items():
        pg, acts = run_panda_gym(task, obj, goal, make_ctl())
        px = run_praxis(task, obj, goal, None, actions=acts)
        n = min(len(pg), len(px))
        obj_dev = np.linalg.norm(px[:n, 6:9] - pg[:n, 6:9], axis=1)
        ee_dev = np.linalg.norm(px[:n, 0:3] - pg[:n, 0:3], axis=1)
        parted = [t for t in range(n) if obj_dev[t] > 0.01]
        results[name] = {
            "steps": n - 1,
            "object_max_mm": float(obj_dev.max() * 1000),
            "ee_max_mm": float(ee_dev.max() * 1000),
            "object_parts_at_step": parted[0] if parted else None,
            "object_final_panda_gym": pg[n - 1, 6:9].tolist(),
            "object_final_praxis": px[n - 1, 6:9].tolist(),
        }
        if args.record:
            os.makedirs(args.record, exist_ok=True)
            with open(os.path.join(args.record, f"{name}.csv"), "w", newline="") as f:
                w = csv.writer(f)
                w.writerow(["step", "a0", "a1", "a2", "ee_x", "ee_y", "ee_z", "obj_x", "obj_y", "obj_z"])
                for t in range(len(pg)):
                    a = acts[t - 1] if t > 0 else np.zeros(3)
                    w.writerow([t, *map(float, a), *map(float, pg[t, 0:3]), *map(float, pg[t, 6:9])])
    seeds = list(range(args.seeds))
    stats = {}
    for task in ["PandaPush-v3", "PandaSlide-v3"]:
        stats[task] = {
            "panda_gym": success_rate(lambda t=task: gym.make(t), seeds),
            "praxis": success_rate(lambda t=task: gym.make(f"praxis/{t}"), seeds),
            "seeds": len(seeds),
        }
    print("open-loop replay of panda-gym's scripted runs in praxis (per-step deviation)")
    for name, r in results.items():
        print(f"  {name:<14} {r['steps']:>3} steps: object max {r['object_max_mm']:7.2f} mm, end effector max "
              f"{r['ee_max_mm']:6.2f} mm, object parts > 1 cm at step {r['object_parts_at_step']}")
    for task, s in stats.items():
        print(f"  scripted pusher, {s['seeds']} seeds, {task}: success panda-gym {s['panda_gym']:.3f}, "
              f"praxis {s['praxis']:.3f} ({100 * abs(s['panda_gym'] - s['praxis']):.1f} points apart; target <= 5)")
    write_results(args.out, args.record, results, stats)
    return 0


if __name__ == "__main__":
    sys.exit(main())
