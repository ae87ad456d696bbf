"""praxis on a real Ray cluster (two nodes on loopback, started by .ci/run or here by
scripts/ray_cluster.sh): a tiny Tune sweep with every trial's metrics and checkpoint and a
restart that skips finished trials; a trial whose node is killed resumes from its
checkpoint to the uninterrupted result; ES over two Ray actors equals the in-process ES;
praxis.train itself (callback, stop, resume, bad keys)."""

from __future__ import annotations

import filecmp
import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

import praxis

ray = pytest.importorskip("ray")
from ray import tune  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
RAY = str(Path(sys.executable).with_name("ray"))


@pytest.fixture(scope="module")
def cluster():
    """The cluster's address: PRAXIS_RAY_ADDRESS, or a two-node cluster started here.
    The cluster's token (Ray's token authentication) is the file RAY_AUTH_TOKEN_PATH names,
    by default the one scripts/ray_cluster.sh makes in this virtualenv; the nodes the tests
    start inherit it."""
    os.environ.setdefault("RAY_AUTH_TOKEN_PATH", os.path.join(sys.prefix, "ray-auth-token"))
    address = os.environ.get("PRAXIS_RAY_ADDRESS")
    started = False
    if not address:
        script = ROOT / "scripts" / "ray_cluster.sh"
        out = subprocess.run(["bash", str(script), "start", sys.prefix], check=True, capture_output=True, text=True)
        address = out.stdout.strip().splitlines()[-1]
        started = True
    ray.init(address=address, include_dashboard=False, log_to_driver=False)
    deadline = time.time() + 60
    while sum(1 for n in ray.nodes() if n["Alive"]) < 2 and time.time() < deadline:
        time.sleep(0.5)
    assert sum(1 for n in ray.nodes() if n["Alive"]) >= 2, "the cluster needs two nodes"
    yield address
    ray.shutdown()
    if started:
        subprocess.run(["bash", str(ROOT / "scripts" / "ray_cluster.sh"), "stop", sys.prefix])


def _deterministic(row: dict) -> dict:
    return {k: v for k, v in row.items() if k not in ("seconds", "steps_per_second")}


# --- praxis.train (no Ray needed, but it is what the trainable runs) ---------------------


def test_train_reports_every_update_stops_on_an_exception_and_resumes(tmp_path):
    cfg = {"total_timesteps": 12 * 400, "n_steps": 100, "num_envs": 4, "hidden": [16, 16], "seed": 3}
    rows = []
    whole = praxis.train("ppo", cfg, tmp_path / "whole", preset="point", on_progress=rows.append)
    assert [r["update"] for r in rows] == list(range(12))
    assert whole["updates"] == 12

    class Stop(Exception):
        pass

    def stop_at_5(m):
        if m["update"] == 5:
            raise Stop()

    with pytest.raises(Stop):
        praxis.train("ppo", cfg, tmp_path / "stopped", preset="point", on_progress=stop_at_5)
    assert (tmp_path / "stopped" / "status.txt").read_text().strip() == "interrupted"
    again = []
    praxis.train("ppo", cfg, tmp_path / "stopped", preset="point", resume=True, on_progress=again.append)
    assert [r["update"] for r in again] == list(range(6, 12))
    assert _deterministic(again[-1]) == _deterministic(rows[-1])
    assert filecmp.cmp(
        tmp_path / "whole" / "policy" / "actor" / "weights.safetensors",
        tmp_path / "stopped" / "policy" / "actor" / "weights.safetensors",
        shallow=False,
    )


def test_train_names_bad_keys_learners_and_presets(tmp_path):
    with pytest.raises(ValueError, match="learning_rat"):
        praxis.train("ppo", {"learning_rat": 1e-3}, tmp_path / "a", preset="point")
    with pytest.raises(ValueError, match="learner"):
        praxis.train("dqn", {}, tmp_path / "b")
    with pytest.raises(ValueError, match="preset"):
        praxis.train("ppo", {}, tmp_path / "c", preset="t99")
    with pytest.raises(ValueError, match="lr_schedule|step"):
        praxis.train("ppo", {"lr_schedule": "step"}, tmp_path / "d", preset="point")
    with pytest.raises(ValueError, match="resume"):
        praxis.train("ppo", {}, tmp_path / "e", preset="point", resume=True)
    with pytest.raises(ValueError, match="data"):
        praxis.train("ik", {}, tmp_path / "f")
    assert praxis.default_config("ppo", "75")["total_timesteps"] > 0


def test_the_ray_command_names_a_bad_key_and_exits_2(tmp_path):
    p = subprocess.run(
        [sys.executable, "-m", "praxis.ray", "sweep", "--grid", "learning_rat=1,2", "--out", str(tmp_path / "s")],
        capture_output=True,
        text=True,
    )
    assert p.returncode == 2, p.stderr
    assert "learning_rat" in p.stderr and "learning_rate" in p.stderr, p.stderr
    assert not (tmp_path / "s" / "tune").exists()


# --- Ray Tune ------------------------------------------------------------------------------


TINY = {"total_timesteps": 8 * 400, "n_steps": 100, "num_envs": 4, "hidden": [16, 16]}


def test_a_tiny_sweep_completes_and_a_restart_skips_finished_trials(cluster, tmp_path):
    from praxis.ray import sweep

    grid = {"learning_rate": [3e-4, 1e-3], "seed": [0, 1]}
    out = tmp_path / "sweep"
    rows = sweep(out, preset="point", grid=grid, fixed=TINY, asha=False, eval_episodes=5, verbose=0)
    assert len(rows) == 4
    assert sorted((r["learning_rate"], r["seed"]) for r in rows) == [(3e-4, 0), (3e-4, 1), (1e-3, 0), (1e-3, 1)]
    for r in rows:
        assert r["finished"] and r["error"] == "" and r["timesteps"] == 8 * 400, r
        assert 0.0 <= r["eval_success_rate"] <= 1.0
        trial = Path(r["trial_dir"])
        checkpoints = sorted(trial.glob("checkpoint_*"))
        assert checkpoints, f"{trial}: no checkpoint"
        assert (checkpoints[-1] / "run" / "policy" / "actor" / "weights.safetensors").exists()
        assert (checkpoints[-1] / "run" / "status.txt").read_text().strip() == "complete"
        lines = (trial / "result.json").read_text().splitlines()
        assert len(lines) == 9  # 8 updates, then the final figures
        assert json.loads(lines[-1])["finished"] is True
    for f in ("config.txt", "results.csv", "summary.md", "success_vs_config.svg"):
        assert (out / f).stat().st_size > 0, f
    assert (out / "success_vs_config.svg").read_text().startswith("<svg")
    # The same trials of two seeds of one config differ; one seed's figures equal praxis.train's.
    ref = praxis.train("ppo", dict(TINY, learning_rate=1e-3, seed=1), tmp_path / "ref", preset="point")
    mine = next(r for r in rows if r["learning_rate"] == 1e-3 and r["seed"] == 1)
    assert mine["success_rate"] == ref["success_rate"] or (
        mine["success_rate"] != mine["success_rate"] and ref["success_rate"] != ref["success_rate"]
    )

    def state():
        results = {p.parent.name: p.read_text() for p in out.glob("tune/trials/*/result.json")}
        return results, sorted(p.name for p in out.glob("tune/trials/*/checkpoint_*"))

    before = state()
    t = time.time()
    again = sweep(out, preset="point", grid=grid, fixed=TINY, asha=False, eval_episodes=5, verbose=0)
    assert time.time() - t < 30
    assert state() == before, "a finished trial ran again"
    assert [r["eval_success_rate"] for r in again] == [r["eval_success_rate"] for r in rows]


def test_asha_stops_trials_only_below_the_budget_and_evaluates_those_that_pass(cluster, tmp_path):
    from praxis.ray import sweep

    grid = {"learning_rate": [1e-4, 3e-4, 1e-3], "seed": [0, 1]}
    rows = sweep(tmp_path / "asha", preset="point", grid=grid, fixed=TINY, eval_episodes=5, verbose=0)
    assert len(rows) == 6
    done = [r for r in rows if r["finished"]]
    assert done, "ASHA stopped every trial"
    for r in rows:
        assert r["error"] == "", r
        if r["finished"]:
            # Past the last rung (90 % of the budget): run to the end and evaluated.
            assert r["timesteps"] == 8 * 400 and 0.0 <= r["eval_success_rate"] <= 1.0, r
        else:
            # Stopped at a rung (10 % or 30 % or 90 % of the budget), never at the budget.
            assert r["timesteps"] < 8 * 400, r


def _kill_session(sid: int) -> None:
    """SIGKILL every process of session `sid`: a node's raylet, agents and workers."""
    for proc in Path("/proc").iterdir():
        if not proc.name.isdigit():
            continue
        try:
            if os.getsid(int(proc.name)) == sid:
                os.kill(int(proc.name), signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass


def _start_victim(address: str) -> subprocess.Popen:
    return subprocess.Popen(
        [
            RAY,
            "start",
            "--address",
            address,
            "--node-ip-address",
            "127.0.0.1",
            "--num-cpus",
            "1",
            "--resources",
            '{"victim": 1}',
            "--block",
            "--disable-usage-stats",
        ],
        start_new_session=True,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )


def _victim_alive() -> bool:
    return any(n["Alive"] and n["Resources"].get("victim") for n in ray.nodes())


#: Updates of the killed trial: long enough (about 20 s in CI) that the kill lands mid-run.
UPDATES = 400


def test_a_trial_whose_node_is_killed_resumes_from_its_checkpoint(cluster, tmp_path):
    from praxis.ray import trainable

    cfg = {"total_timesteps": UPDATES * 400, "n_steps": 100, "num_envs": 4, "hidden": [32, 32], "seed": 5}
    victim = _start_victim(cluster)
    replacement = None
    try:
        deadline = time.time() + 60
        while not _victim_alive() and time.time() < deadline:
            time.sleep(0.5)
        assert _victim_alive(), "the victim node did not join"
        storage = tmp_path / "tune"
        tuner = tune.Tuner(
            tune.with_resources(trainable, {"cpu": 1, "victim": 1}),
            param_space=dict(cfg, preset="reach", eval_episodes=10, threads=1),
            run_config=tune.RunConfig(
                name="kill",
                storage_path=str(storage),
                failure_config=tune.FailureConfig(max_failures=3),
                verbose=0,
            ),
        )
        results = {}
        fit = threading.Thread(target=lambda: results.setdefault("grid", tuner.fit()))
        fit.start()
        # Kill the node once the trial's praxis run has passed its third checkpoint: the
        # first (update 10) went to Tune with update 10's report, which returned before the
        # run went on, and 20 updates later the driver has registered it.
        from praxis.ray.trainable import checkpoint_step

        def step() -> int:
            return max([checkpoint_step(p) or 0 for p in storage.glob("kill/*/run")] + [0])

        deadline = time.time() + 120
        while step() < 30 and time.time() < deadline:
            time.sleep(0.02)
        assert list(storage.glob("kill/*/checkpoint_*")), "no checkpoint reported"
        assert 30 <= step() < UPDATES, f"the kill came at step {step()}"
        _kill_session(victim.pid)
        victim.wait(timeout=30)
        deadline = time.time() + 60
        while _victim_alive() and time.time() < deadline:
            time.sleep(0.2)
        replacement = _start_victim(cluster)
        fit.join(timeout=300)
        assert not fit.is_alive(), "the sweep did not finish"
    finally:
        for p in (victim, replacement):
            if p is not None and p.poll() is None:
                _kill_session(p.pid)
    grid = results["grid"]
    assert grid.num_errors == 0
    result = grid[0]
    m = result.metrics
    assert m["finished"] and m["resumed"], m
    assert m["timesteps"] == UPDATES * 400

    ref_dir = tmp_path / "reference"
    ref = praxis.train("ppo", cfg, ref_dir, preset="reach")
    ev = praxis.evaluate_policy(ref_dir, 10)
    for k in ("update", "timesteps", "mean_return", "success_rate", "policy_loss", "value_loss", "approx_kl"):
        assert m[k] == ref[k] or (m[k] != m[k] and ref[k] != ref[k]), k
    assert m["eval_success_rate"] == ev["success_rate"]
    assert m["eval_mean_distance"] == ev["mean_distance"]
    with result.checkpoint.as_directory() as d:
        assert filecmp.cmp(
            Path(d) / "run" / "policy" / "actor" / "weights.safetensors",
            ref_dir / "policy" / "actor" / "weights.safetensors",
            shallow=False,
        )


def test_a_sweep_of_an_off_policy_learner(cluster, tmp_path):
    from praxis.ray import sweep

    fixed = {
        "total_timesteps": 1000,
        "learning_starts": 200,
        "eval_freq": 500,
        "checkpoint_freq": 500,
        "batch_size": 32,
        "hidden": [16, 16],
    }
    rows = sweep(
        tmp_path / "s",
        learner="tqc",
        preset="point-goal",
        grid={"seed": [0, 1]},
        fixed=fixed,
        asha=False,
        eval_episodes=3,
        verbose=0,
    )
    assert len(rows) == 2
    for r in rows:
        assert r["finished"] and r["error"] == "" and r["timesteps"] == 1000, r
        assert 0.0 <= r["eval_success_rate"] <= 1.0
        checkpoints = sorted(Path(r["trial_dir"]).glob("checkpoint_*"))
        assert (checkpoints[-1] / "run" / "checkpoint" / "replay.safetensors").exists()
    ref = praxis.train("tqc", dict(fixed, eval_episodes=3, seed=1), tmp_path / "ref", preset="point-goal")
    mine = next(r for r in rows if r["seed"] == 1)
    assert ref["gradient_steps"] == 800
    assert mine["success_rate"] == ref["success_rate"] or (
        mine["success_rate"] != mine["success_rate"] and ref["success_rate"] != ref["success_rate"]
    )


# --- distributed ES ----------------------------------------------------------------------------


def test_es_over_two_ray_actors_equals_the_in_process_es(cluster, tmp_path):
    from praxis.ray import RayEsWorkers, train_es

    cfg = {"dof": ["SHOULDER"], "hidden": [16], "episodes": 40, "es_pairs": 9, "eval_targets": 50, "seed": 11}
    single = praxis.train("blackbox", cfg, tmp_path / "single")
    split = train_es(cfg, tmp_path / "ray", num_workers=2)
    assert split == {**single, "seconds": split["seconds"]}
    assert filecmp.cmp(
        tmp_path / "single" / "model" / "weights.safetensors",
        tmp_path / "ray" / "model" / "weights.safetensors",
        shallow=False,
    )
    with pytest.raises(ValueError, match="optimizer"):
        train_es(dict(cfg, optimizer="de"), tmp_path / "de")
    with pytest.raises(ValueError, match="num_workers"):
        RayEsWorkers(0)
