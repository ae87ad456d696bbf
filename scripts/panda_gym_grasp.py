"""panda-gym's PickAndPlace, Stack and Flip against praxis's, step by step and in
statistics, with praxis's scripted experts (`praxis.experts`) driving both.

Replay: the PickAndPlace expert run closed loop in panda-gym (the cube and a goal in the air
placed), its actions fed open loop to praxis; per step the cube's, the end effector's and
the fingers' deviation, split into the steps up to the grasp (targets: cube within 1 cm)
and those while the cube is carried (within 2 cm). The grasp is the first step the fingers
close on the cube in panda-gym (width < 5 cm); carried, the steps after it with the cube
above 3 cm.

Statistics: each task's expert on both simulators over seeds 0..N-1 (each env's own goal and
object sampling), success rates compared (target: within 5 points).

`--record DIR` writes the replay and the statistics as the fixtures
`crates/praxis-env/tests/panda_gym_grasp.rs` reads. Needs panda-gym and the praxis package
(scripts/bench_panda_gym_grasp.sh installs both into target/bench-venv).
"""

import argparse
import csv
import os
import sys

import numpy as np
from panda_gym_push_replay import flat, write_results

# name: (task, object, goal, steps)
SEQUENCES = {
    "pick-carry": ("PandaPickAndPlace-v3", [0.05, 0.05, 0.02], [-0.1, -0.1, 0.2], 50),
    "pick-place-table": ("PandaPickAndPlace-v3", [-0.05, 0.08, 0.02], [0.1, -0.08, 0.02], 50),
}
TASKS = [
    "PandaReach-v3",
    "PandaPush-v3",
    "PandaSlide-v3",
    "PandaPickAndPlace-v3",
    "PandaStack-v3",
    "PandaFlip-v3",
    "PandaPickAndPlaceJoints-v3",
    "PandaStackJoints-v3",
]


def ensure_flip_texture():
    """panda-gym 3.0.7's wheel on PyPI lacks `assets/colored_cube.png`, which its Flip loads
    (PyBullet raises "Error loading texture"): write a plain 8 x 8 PNG in its place. The
    texture is only drawn, never simulated."""
    import struct
    import zlib

    import panda_gym.assets

    path = os.path.join(panda_gym.assets.get_data_path(), "colored_cube.png")
    if os.path.exists(path):
        return

    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)

    rows = b"".join(b"\x00" + bytes([200, 120, 40]) * 8 for _ in range(8))
    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 8, 8, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b"")
    with open(path, "wb") as f:
        f.write(png)


def run_panda_gym(task, obj, goal, steps):
    """The expert closed loop in panda-gym, with the object and goal placed; the observations
    and actions. The episode is not ended on success: the goal is placed out of the cube's
    reach of success until the carry (`goal` far from `obj`)."""
    import gymnasium as gym
    import panda_gym  # noqa: F401
    from praxis.experts import Expert

    env = gym.make(task).unwrapped
    env.reset(seed=0)
    env.task.goal = np.array(goal, float)
    env.sim.set_base_pose("object", np.array(obj, float), np.array([0.0, 0.0, 0.0, 1.0]))
    env.sim.set_base_pose("target", np.array(goal, float), np.array([0.0, 0.0, 0.0, 1.0]))
    expert = Expert(task)
    obs = flat(env._get_obs())
    rows, acts = [obs], []
    for _ in range(steps):
        a = expert(obs.astype(np.float32))
        acts.append(np.asarray(a, float))
        o, _, terminated, _, _ = env.step(a)
        obs = flat(o)
        rows.append(obs)
        if terminated:
            break
    env.close()
    return np.array(rows), np.array(acts)


def run_praxis(task, obj, goal, actions):
    import gymnasium as gym
    import praxis  # noqa: F401

    env = gym.make(f"praxis/{task}").unwrapped
    o, _ = env.reset(seed=0, options={"target": goal, "object": obj})
    rows = [flat(o)]
    for a in actions:
        o, _, terminated, _, _ = env.step(np.asarray(a, float))
        rows.append(flat(o))
        if terminated:
            break
    return np.array(rows)


def success_rate(make, task, seeds):
    from praxis.experts import Expert

    expert = Expert(task)
    wins = 0
    for s in seeds:
        env = make()
        o, _ = env.reset(seed=s)
        expert.reset()
        while True:
            o, _, terminated, truncated, info = env.step(expert(o))
            if terminated or truncated:
                break
        wins += bool(info["is_success"])
        env.close()
    return wins / len(seeds)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--record", help="write the fixtures here")
    ap.add_argument("--seeds", type=int, default=200)
    ap.add_argument("--tasks", default=",".join(TASKS))
    ap.add_argument("--out", default="target/bench/panda_gym_grasp.json")
    args = ap.parse_args()
    import gymnasium as gym
    import panda_gym  # noqa: F401
    import praxis  # noqa: F401

    ensure_flip_texture()
    results = {}
    for name, (task, obj, goal, steps) in SEQUENCES.items():
        pg, acts = run_panda_gym(task, obj, goal, steps)
        px = run_praxis(task, obj, goal, acts)
        n = min(len(pg), len(px))
        cube = np.linalg.norm(px[:n, 7:10] - pg[:n, 7:10], axis=1)
        ee = np.linalg.norm(px[:n, 0:3] - pg[:n, 0:3], axis=1)
        width = np.abs(px[:n, 6] - pg[:n, 6])
        # The fingers start closed: the grasp is their first closing after they opened.
        opened = next((t for t in range(n) if pg[t, 6] > 0.06), n)
        closed = [t for t in range(opened, n) if pg[t, 6] < 0.05]
        grasp = closed[0] if closed else n
        carried = [t for t in range(grasp, n) if pg[t, 9] > 0.03]
        results[name] = {
            "steps": n - 1,
            "grasp_step": grasp,
            "carried_steps": len(carried),
            "cube_max_mm_to_grasp": float(cube[: grasp + 1].max() * 1000),
            "cube_max_mm_carried": float(cube[carried].max() * 1000) if carried else None,
            "ee_max_mm": float(ee.max() * 1000),
            "width_max_mm": float(width.max() * 1000),
            "width_closed_panda_gym_mm": float(pg[grasp, 6] * 1000) if grasp < n else None,
            "width_closed_praxis_mm": float(px[grasp, 6] * 1000) if grasp < n else None,
            "cube_final_panda_gym": pg[n - 1, 7:10].tolist(),
            "cube_final_praxis": px[n - 1, 7:10].tolist(),
        }
        if args.record:
            os.makedirs(args.record, exist_ok=True)
            with open(os.path.join(args.record, f"{name}.csv"), "w", newline="") as f:
                w = csv.writer(f)
                w.writerow(["step", "a0", "a1", "a2", "a3", "ee_x", "ee_y", "ee_z", "width", "obj_x", "obj_y", "obj_z"])
                for t in range(len(pg)):
                    a = acts[t - 1] if t > 0 else np.zeros(4)
                    w.writerow([t, *map(float, a), *map(float, pg[t, 0:3]), float(pg[t, 6]), *map(float, pg[t, 7:10])])
    seeds = list(range(args.seeds))
    stats = {}
    for task in args.tasks.split(","):
        stats[task] = {
            "panda_gym": success_rate(lambda t=task: gym.make(t), task, seeds),
            "praxis": success_rate(lambda t=task: gym.make(f"praxis/{t}"), task, seeds),
            "seeds": len(seeds),
        }
        s = stats[task]
        print(f"  expert, {s['seeds']} seeds, {task}: success panda-gym {s['panda_gym']:.3f}, "
              f"praxis {s['praxis']:.3f} ({100 * abs(s['panda_gym'] - s['praxis']):.1f} points apart)", flush=True)
    print("open-loop replay of the PickAndPlace expert's panda-gym runs in praxis")
    for name, r in results.items():
        print(f"  {name}: {r['steps']} steps, grasp at step {r['grasp_step']}, carried {r['carried_steps']} steps; "
              f"cube max {r['cube_max_mm_to_grasp']:.2f} mm to the grasp (target 10), "
              f"{r['cube_max_mm_carried']} mm carried (target 20); end effector max {r['ee_max_mm']:.2f} mm; "
              f"width closed {r['width_closed_panda_gym_mm']} vs {r['width_closed_praxis_mm']} mm")
    write_results(args.out, args.record, results, stats)
    return 0


if __name__ == "__main__":
    sys.exit(main())
