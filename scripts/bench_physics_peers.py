"""Physics steps/s of praxis's bundled 9-DoF Panda URDF in MuJoCo and PyBullet, at the
timesteps given, one thread: the peers of `praxis bench physics`.

MuJoCo compiles the URDF itself (no actuators: `mj_step` with the joints free, the cost of
the physics alone), measured with contacts on (its default: self-collision of non-adjacent
links) and off; PyBullet loads it with a fixed base and steps it under its position
motors (`POSITION_CONTROL`, what panda-gym uses)."""

import argparse
import json
import time

URDF = "crates/praxis-robot/src/bundled/panda.urdf"
REST = [0.0, -0.785398, 0.0, -2.356194, 0.0, 1.570796, 0.785398, 0.04, 0.04]


def mujoco_steps_per_s(dt, steps, contacts):
    import mujoco

    m = mujoco.MjModel.from_xml_path(URDF)
    m.opt.timestep = dt
    if not contacts:
        m.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    d = mujoco.MjData(m)
    d.qpos[:] = REST
    mujoco.mj_forward(m, d)
    mujoco.mj_step(m, d, nstep=100)  # warm up
    start = time.perf_counter()
    mujoco.mj_step(m, d, nstep=steps)
    return steps / (time.perf_counter() - start)


def pybullet_steps_per_s(dt, steps):
    import pybullet as p

    c = p.connect(p.DIRECT)
    p.setGravity(0, 0, -9.81, physicsClientId=c)
    p.setTimeStep(dt, physicsClientId=c)
    b = p.loadURDF(URDF, useFixedBase=True, physicsClientId=c)
    joints = [j for j in range(p.getNumJoints(b, physicsClientId=c))
              if p.getJointInfo(b, j, physicsClientId=c)[2] != p.JOINT_FIXED]
    for j, q in zip(joints, REST):
        p.resetJointState(b, j, q, physicsClientId=c)
    p.setJointMotorControlArray(b, joints, p.POSITION_CONTROL, targetPositions=REST[: len(joints)],
                                physicsClientId=c)
    for _ in range(100):
        p.stepSimulation(physicsClientId=c)
    start = time.perf_counter()
    for _ in range(steps):
        p.stepSimulation(physicsClientId=c)
    rate = steps / (time.perf_counter() - start)
    p.disconnect(physicsClientId=c)
    return rate


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--dt", default="0.001,0.002,0.0041666666666666667")
    ap.add_argument("--steps", type=int, default=20000)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    rows = []
    for dt in map(float, a.dt.split(",")):
        rows.append({
            "timestep": dt,
            "mujoco_steps_per_s": mujoco_steps_per_s(dt, a.steps, True),
            "mujoco_no_contact_steps_per_s": mujoco_steps_per_s(dt, a.steps, False),
            "pybullet_steps_per_s": pybullet_steps_per_s(dt, a.steps),
        })
    json.dump(rows, open(a.out, "w"), indent=2)


if __name__ == "__main__":
    main()
