"""Faults, noise and tracking on the mobile flock: who is hit, what a dead robot does,
repair after deaths, message loss, and determinism with all of it on."""

import json
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from swarm_mj.config import load_experiment
from swarm_mj.growth import DEAD
from swarm_mj.sim import Trial, run_trial
from swarm_mj.sim.camera import Tracker
from swarm_mj.sim.faults import DEATH, Faults
from swarm_mj.sim.noise import SensorNoise

ROOT = Path(__file__).parents[1]
FIG5 = str(ROOT / "experiments" / "fig5_creature.toml")
KILL2 = ["faults.kill_count=2", "faults.kill_time=60", "repair.timeout=3"]


def _faults(**kw):
    keys = dict(kill_time=1.0, kill_count=0, kill_from="structure", kill_rate=0.0,
                remove_dead=False, stall_time=0.0, stall_count=0, mute_time=0.0, mute_count=0)
    keys.update(kw)
    return Faults(SimpleNamespace(**keys), 6, 0, 0.1, np.random.default_rng(0))


@pytest.mark.parametrize("kill_from, allowed", [
    ("structure", {1, 2}), ("free", {3, 4, 5}), ("any", {1, 2, 3, 4, 5}), ("seed", {0})])
def test_kill_from_picks_among_the_eligible_robots(kill_from, allowed):
    inside = np.array([True, True, True, False, False, False])
    f = _faults(kill_count=5, kill_from=kill_from)
    assert f.step(0.9, inside) == []  # not yet
    hit = f.step(1.0, inside)
    assert {x.robot for x in hit} == allowed and all(x.kind == DEATH for x in hit)
    assert set(np.flatnonzero(f.dead)) == allowed
    assert any("robots eligible" in e for e in f.events) == (len(allowed) < 5)
    assert f.summary()["killed"] == [{"robot": r, "time": 1.0} for r in sorted(allowed)]


def test_stalled_and_mute_robots_are_frozen_or_silent_not_both():
    f = _faults(stall_count=1, stall_time=1.0, mute_count=1, mute_time=1.0, kill_from="any")
    f.step(1.0, np.ones(6, dtype=bool))
    assert f.stalled.sum() == 1 and f.mute.sum() == 1
    assert np.array_equal(f.frozen, f.stalled) and np.array_equal(f.silent, f.mute)


def test_a_kill_rate_kills_at_about_its_rate():
    f = _faults(kill_rate=3600.0 * 0.01, kill_from="any")  # 1 % per robot per 0.1 s tick
    inside = np.ones(6, dtype=bool)
    ticks = [k for k in range(2000) if f.step(k * 0.1, inside)]
    assert f.dead[1:].all() and not f.dead[0]  # "any" spares the seed
    assert 100 < np.mean(ticks) < 600  # mean of 5 deaths at 1 %/tick: about 100-230 ticks


def test_fig5_two_structure_robots_killed_at_60s_the_structure_repairs():
    cfg = load_experiment(FIG5, KILL2)
    trial = Trial(cfg, 0)
    while trial.sim_time < 60.05:
        trial.tick()
    dead = np.flatnonzero(trial.faults.dead)
    assert len(dead) == 2 and 0 not in dead
    pose_at_death = trial.world.poses[dead]
    info = trial.tick()
    frame = trial.frame(info)
    assert np.all(frame.robot_state[dead] == DEAD)
    for _ in range(300):
        trial.tick()
    assert np.allclose(trial.world.poses[dead, :2], pose_at_death[:, :2], atol=0.02)  # bodies
    assert not set(dead) & set(trial.growth.live_links()[:, :2].ravel())
    m = run_trial(cfg, 0)
    assert [k["robot"] for k in m["killed"]] == sorted(dead.tolist())


def test_two_killed_structure_robots_are_regrown_in_most_seeds():
    """Repair as a statistic over seeds 0-9, not one trajectory: 2 robots of the structure
    die at t = 20 s; measured 9 of 10 killed and regrown (``t_repaired_s``; seed 4 had no
    robot but the seed in its structure at 20 s, so nobody was killed), the suite asks 8."""
    cfg = load_experiment(FIG5, KILL2 + ["faults.kill_time=20"])
    runs = [run_trial(cfg, seed) for seed in range(10)]
    repaired = [m for m in runs if len(m["killed"]) == 2 and m["t_repaired_s"] is not None]
    assert len(repaired) >= 8
    assert all(20.0 < m["t_repaired_s"] <= m["sim_time_s"] and m["phenotype"] == "match"
               for m in repaired)


def test_remove_dead_parks_the_bodies_outside_the_arena():
    cfg = load_experiment(FIG5, KILL2 + ["faults.remove_dead=true", "faults.kill_time=10"])
    trial = Trial(cfg, 1)
    while trial.sim_time < 10.2:
        trial.tick()
    dead = np.flatnonzero(trial.faults.dead)
    assert len(dead) == 2 and np.all(trial.world.poses[dead, 0] > 10.0)


def test_a_dead_seed_never_regrows():
    cfg = load_experiment(FIG5, ["faults.kill_count=1", "faults.kill_time=20",
                                 "faults.kill_from=seed", "repair.timeout=3",
                                 "stop.max_time=60"])
    m = run_trial(cfg, 0)
    assert m["killed"] == [{"robot": 0, "time": 20.0}]
    assert m["phenotype"] != "match" and m["links"] == [] and m["t_repaired_s"] is None


def test_fig5_with_20_percent_message_loss_still_grows():
    m = run_trial(load_experiment(FIG5, ["medium.loss=0.2"]), 0)
    assert m["completed"] and m["phenotype"] == "match"


def test_mobile_flock_with_latency_and_duplication_keeps_the_link_invariants():
    cfg = load_experiment(FIG5, ["medium.loss=0.1", "medium.latency=2", "medium.duplicate=0.3",
                                 "stop.max_time=40"])
    trial = Trial(cfg, 2)
    while trial.sim_time < 40:
        trial.tick()
        assert "a port over capacity" not in trial.growth.consistency_errors()
    assert trial.phenotype == "match" and trial.growth.consistency_errors() == []


ALL_ON = ["faults.kill_count=2", "faults.kill_time=3", "faults.kill_from=any",
          "faults.kill_rate=200", "faults.stall_count=1", "faults.stall_time=2",
          "repair.timeout=1", "noise.ir_sigma=0.005", "noise.ir_dropout=0.1",
          "noise.wheel_sigma=0.1", "noise.wheel_slip=0.05", "tracking.position_sigma=0.01",
          "tracking.yaw_sigma=0.05", "tracking.rate=5", "medium.loss=0.2", "stop.max_time=8"]


def test_same_seed_same_state_hash_with_faults_on_in_one_process_and_across_processes(
        tmp_path):
    cfg = load_experiment(FIG5, ALL_ON)
    a, b, c = run_trial(cfg, 5), run_trial(cfg, 5), run_trial(cfg, 6)
    assert a["state_hash"] == b["state_hash"] != c["state_hash"]
    assert a["killed"] == b["killed"] and len(a["killed"]) >= 2 and a["stalled"]
    sets = [x for kv in ALL_ON for x in ("--set", kv)]
    res = subprocess.run([sys.executable, "-m", "swarm_mj.cli", "run", FIG5, "--seed", "5",
                          "--out", str(tmp_path), "--quiet", *sets], capture_output=True,
                         text=True)
    assert res.returncode == 0, res.stderr
    other = json.loads((tmp_path / "metrics.json").read_text())
    assert other["state_hash"] == a["state_hash"]


def test_noise_off_changes_and_draws_nothing():
    off = SimpleNamespace(ir_sigma=0.0, ir_dropout=0.0, wheel_sigma=0.0, wheel_slip=0.0)
    rng = np.random.default_rng(0)
    ranges, wheels = np.full((3, 8), 0.05), np.ones((3, 2))
    noise = SensorNoise(off, rng)
    assert noise.ir(ranges, 0.05) is ranges and noise.wheels(wheels) is wheels
    tracker = Tracker(SimpleNamespace(position_sigma=0.0, yaw_sigma=0.0, rate=0.0), 0.1, rng)
    poses = np.zeros((3, 3))
    assert tracker.seen(0.0, poses) is poses
    assert rng.random() == np.random.default_rng(0).random()  # nothing drawn


def test_ir_noise_keeps_readings_in_range_and_dropout_reads_nothing():
    noise = SensorNoise(SimpleNamespace(ir_sigma=0.01, ir_dropout=1.0, wheel_sigma=0.0,
                                        wheel_slip=1.0), np.random.default_rng(0))
    assert np.all(noise.ir(np.full((4, 8), 0.02), 0.05) == 0.05)
    assert np.all(noise.wheels(np.ones((4, 2))) == 0.0)
    noisy = SensorNoise(SimpleNamespace(ir_sigma=0.05, ir_dropout=0.0, wheel_sigma=0.0,
                                        wheel_slip=0.0), np.random.default_rng(1))
    out = noisy.ir(np.full((50, 8), 0.02), 0.05)
    assert out.min() >= 0.0 and out.max() <= 0.05 and out.std() > 0.0


def test_the_camera_holds_its_frame_between_shots():
    tracker = Tracker(SimpleNamespace(position_sigma=0.01, yaw_sigma=0.0, rate=2.0), 0.1,
                      np.random.default_rng(0))
    poses = np.zeros((5, 3))
    first = tracker.seen(0.0, poses)
    assert not np.array_equal(first, poses)  # noisy
    assert np.array_equal(tracker.seen(0.3, poses + 1.0), first)  # held: next shot at 0.5 s
    assert np.abs(tracker.seen(0.5, poses + 1.0)[:, :2] - 1.0).max() < 0.1  # a new shot


def test_dead_robots_have_their_own_colour_in_the_videos():
    from swarm_mj.observe.colors import STATE_RGB, STATE_RGB_LIT, state_rgb

    states = np.array([0, 1, 2, DEAD])
    for palette in (STATE_RGB, STATE_RGB_LIT):
        fills = state_rgb(states, palette)
        assert len({tuple(c) for c in fills}) == 4  # dead is drawn unlike any other state
        assert fills[3].max() < 60  # near black
