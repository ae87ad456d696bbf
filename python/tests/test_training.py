"""praxis.train as a user drives it: a resume refuses a changed setting as the CLI does, and
Ctrl-C stops a run promptly with its checkpoint written, raising KeyboardInterrupt."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time

import pytest

import praxis

TINY = {"total_timesteps": 4 * 400, "n_steps": 100, "num_envs": 4, "hidden": [16, 16], "seed": 3}


def test_a_resume_refuses_a_changed_setting_and_keeps_the_config(tmp_path):
    out = tmp_path / "run"
    praxis.train("ppo", TINY, out, preset="point")
    config = (out / "config.txt").read_text()
    with pytest.raises(ValueError, match=r"`seed` \(3 in config.txt, 4 given\)"):
        praxis.train("ppo", dict(TINY, seed=4), out, resume=True)
    with pytest.raises(ValueError, match="preset"):
        praxis.train("ppo", TINY, out, preset="73", resume=True)
    assert (out / "config.txt").read_text() == config, "config.txt is untouched"
    # The same settings (and the run's own preset) continue it; the length may grow.
    done = praxis.train("ppo", dict(TINY, total_timesteps=8 * 400), out, preset="point", resume=True)
    assert done["updates"] == 8
    assert "total_timesteps = 3200" in (out / "config.txt").read_text()


CHILD = """
import json, sys, praxis
cfg = json.loads(sys.argv[2])
try:
    praxis.train("ppo", cfg, sys.argv[1], preset="point")
except KeyboardInterrupt:
    print("KeyboardInterrupt", flush=True)
    sys.exit(0)
print("completed", flush=True)
"""


@pytest.mark.skipif(sys.platform == "win32", reason="SIGINT")
def test_ctrl_c_stops_a_run_with_its_checkpoint_and_raises_keyboard_interrupt(tmp_path):
    out = tmp_path / "run"
    cfg = dict(TINY, total_timesteps=400 * 100_000)  # hours, uninterrupted
    child = subprocess.Popen(
        [sys.executable, "-c", CHILD, str(out), json.dumps(cfg)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.time() + 60
    while not (out / "metrics.csv").exists() and time.time() < deadline:
        time.sleep(0.05)
    assert (out / "metrics.csv").exists(), "the run started"
    child.send_signal(signal.SIGINT)
    try:
        stdout, stderr = child.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        child.kill()
        pytest.fail("Ctrl-C did not stop praxis.train within 30 s")
    assert child.returncode == 0, stderr
    assert stdout.strip() == "KeyboardInterrupt", (stdout, stderr)
    assert (out / "status.txt").read_text().strip() == "interrupted"
    assert (out / "checkpoint" / "manifest.txt").is_file()


OFF = {
    "total_timesteps": 1500,
    "learning_starts": 200,
    "eval_freq": 500,
    "checkpoint_freq": 500,
    "eval_episodes": 2,
    "batch_size": 32,
    "hidden": [16, 16],
    "seed": 2,
}


@pytest.mark.parametrize("learner", ["sac", "td3", "tqc"])
def test_off_policy_learners_train_evaluate_and_resume(tmp_path, learner):
    out = tmp_path / learner
    rows = []
    done = praxis.train(learner, OFF, out, preset="point", on_progress=rows.append)
    assert [r["round"] for r in rows] == [0, 1, 2]
    assert done["gradient_steps"] == 1300 and done["timesteps"] == 1500
    assert (out / "checkpoint" / "replay.safetensors").is_file()
    ev = praxis.evaluate_policy(out, episodes=3)
    assert ev["episodes"] == 3 and 0.0 <= ev["success_rate"] <= 1.0
    with pytest.raises(ValueError, match="batch_size"):
        praxis.train(learner, dict(OFF, batch_size=64), out, resume=True)
    longer = praxis.train(learner, dict(OFF, total_timesteps=2000), out, resume=True)
    assert longer["gradient_steps"] == 1800


def test_system2_guides_an_off_policy_learner_and_its_steps_count(tmp_path):
    rows = []
    guided = dict(OFF, total_timesteps=3000, eval_freq=1000, checkpoint_freq=1000, hidden=[32, 32], system2=True)
    done = praxis.train("sac", guided, tmp_path / "g", preset="point-goal", on_progress=rows.append)
    last = rows[-1]
    assert last["system2_searches"] > 0, last
    assert last["all_timesteps"] == last["timesteps"] + last["system2_timesteps"] >= 3000
    assert done["timesteps"] == last["timesteps"] < 3000
    assert (tmp_path / "g" / "checkpoint" / "system2.safetensors").is_file()
    with pytest.raises(ValueError, match="system2.*PointReach-v0"):
        praxis.train("sac", dict(OFF, system2=True), tmp_path / "h", preset="point")
    with pytest.raises(ValueError, match="system2_share"):
        praxis.train("sac", dict(guided, system2_share=1.5), tmp_path / "i", preset="point-goal")


def test_off_policy_configs_and_bad_keys(tmp_path):
    reach = praxis.default_config("tqc", "reach")
    assert (reach["env"], reach["her"], reach["hidden"], reach["n_critics"]) == ("PandaReach-v3", True, [64, 64], 1)
    assert reach["algo"] == "tqc"
    with pytest.raises(ValueError, match="her"):
        praxis.train("sac", dict(OFF, her=True), tmp_path / "a", preset="point")
    with pytest.raises(ValueError, match="buffer_size"):
        praxis.train("td3", dict(OFF, buffer_size=10), tmp_path / "b", preset="point")
    with pytest.raises(ValueError, match="n_stepz"):
        praxis.train("sac", dict(OFF, n_stepz=3), tmp_path / "c", preset="point")
    with pytest.raises(ValueError, match="preset"):
        praxis.train("tqc", OFF, tmp_path / "d", preset="73")


def test_a_pitching_config_takes_the_defaults_of_its_pitcher(tmp_path):
    # The Panda's defaults explore around System 1's answers, which needs hindsight: turning
    # hindsight off alone is refused, naming the Panda default it breaks.
    with pytest.raises(ValueError, match="explore_pitches"):
        praxis.train("pitch", {"pitcher": "panda", "hindsight": False}, tmp_path / "a")
    with pytest.raises(ValueError, match="practice_hit_rate"):
        praxis.train("pitch", {"pitcher": "panda", "practice_hit_rate": 1.5}, tmp_path / "b")
    panda, paper = praxis.default_config("pitch", "panda"), praxis.default_config("pitch")
    assert (panda["pitcher"], panda["hidden"], panda["practice_pitches"]) == ("panda", [12, 12], 128)
    assert (paper["pitcher"], paper["hidden"], paper["practice_pitches"]) == ("humanoid", [3, 3, 3], 0)
    with pytest.raises(ValueError, match="robot"):
        praxis.default_config("pitch", "robot")
