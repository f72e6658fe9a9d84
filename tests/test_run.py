"""``swarm-mj run``: outputs, determinism, one-line errors (sweeps: tests/campaign/)."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from swarm_mj.config import load_experiment
from swarm_mj.sim import run_trial

ROOT = Path(__file__).parents[1]
FIG5 = str(ROOT / "experiments" / "fig5_creature.toml")
SHORT = ["--set", "stop.max_time=3"]


def cli(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "swarm_mj.cli", *args], capture_output=True,
                          text=True, cwd=cwd)


def test_run_writes_metrics_config_and_picture(tmp_path):
    res = cli("run", FIG5, "--seed", "14", "--out", str(tmp_path), "--quiet")
    assert res.returncode == 0, res.stderr
    m = json.loads((tmp_path / "metrics.json").read_text())
    assert set(m) == {"experiment", "seed", "fidelity", "n_robots", "genome", "target_size",
                      "completed", "phenotype", "t_complete_s", "t_equilibrium_s",
                      "sim_time_s", "wall_time_s", "links",
                      "state_hash", "versions", "killed", "stalled", "muted", "t_repaired_s",
                      "t_local_stop_s", "robots_done", "shape"}
    assert (m["killed"], m["t_repaired_s"]) == ([], None)  # faults are off by default
    assert (m["experiment"], m["seed"], m["fidelity"], m["n_robots"]) == (
        "fig5_creature", 14, "planar", 20)
    assert (m["genome"], m["target_size"]) == ("creature", 9)
    assert m["completed"] and m["phenotype"] == "match" and len(m["links"]) == 8
    assert m["t_complete_s"] <= m["t_equilibrium_s"] <= m["sim_time_s"] <= 600
    assert set(m["versions"]) == {"swarm_mj", "mujoco", "numpy", "numba", "scipy", "python"}
    assert len(m["state_hash"]) == 64
    assert all(set(ln) == {"parent", "child", "port"} for ln in m["links"])
    # every robot judged by itself that it was done, after the structure was complete
    assert m["t_complete_s"] < m["t_local_stop_s"] <= m["sim_time_s"] and m["robots_done"] == 20
    shape = m["shape"]
    assert shape["link_crossings"] == 0 and 0.0 < shape["body_extension"] <= 1.0
    assert set(shape["extension"]) == {"X", "Y"} and shape["extension"]["Y"]["chains"] == 2
    assert shape["link_length_m"]["min"] <= shape["link_length_m"]["max"] < 0.432
    cfg = json.loads((tmp_path / "config.json").read_text())
    assert cfg["world"]["n_robots"] == 20 and cfg["motion"]["k_att"] == 0.6
    assert (tmp_path / "final.png").stat().st_size > 1000


def test_summary_and_progress_are_printed(tmp_path):
    res = cli("run", FIG5, "--out", str(tmp_path), *SHORT)
    assert res.returncode == 0
    assert "fig5_creature seed 0 (planar, 20 robots)" in res.stdout
    assert "real time" in res.stderr and "links=" in res.stderr  # the progress line


def test_same_seed_bit_identical_across_processes_and_seeds_differ(tmp_path):
    hashes = []
    for seed, out in ((3, "a"), (3, "b"), (4, "c")):
        assert cli("run", FIG5, "--seed", str(seed), "--out", str(tmp_path / out), "--quiet",
                   *SHORT).returncode == 0
        hashes.append(json.loads((tmp_path / out / "metrics.json").read_text())["state_hash"])
    assert hashes[0] == hashes[1] != hashes[2]
    in_process = run_trial(load_experiment(FIG5, ["stop.max_time=3"]), 3)
    assert in_process["state_hash"] == hashes[0]


def test_set_overrides_reach_the_run(tmp_path):
    res = cli("run", FIG5, "--out", str(tmp_path), "--quiet", "--set", "world.n_robots=12",
              "--fidelity", "wheeled", *SHORT)
    assert res.returncode == 0, res.stderr
    m = json.loads((tmp_path / "metrics.json").read_text())
    assert (m["n_robots"], m["fidelity"]) == (12, "wheeled")


@pytest.mark.parametrize(
    "args, needle",
    [
        (["--set", "motion.k_atx=1"], "motion.k_atx: found an unknown key"),
        (["--set", "world.n_robots=many"], "world.n_robots: found 'many' (str)"),
        (["--set", "world.n_robots=5000"], "fig5_creature.toml: world.n_robots"),  # no room
        (["--set", "genome.params.zz=3"], "fig5_creature.toml: genome.params.zz: found"),
        (["--set", "genome.preset=blob"], "fig5_creature.toml: genome.preset: found 'blob'"),
        (["--seed", "-1"], "--seed"),
        (["--rerun", "sideways"], "--rerun"),
    ],
)
def test_bad_input_is_one_line_exit_2(tmp_path, args, needle):
    res = cli("run", FIG5, "--out", str(tmp_path), "--quiet", *args)
    assert res.returncode == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0], res.stderr
    assert "Traceback" not in res.stderr


def test_missing_experiment_file(tmp_path):
    res = cli("run", str(tmp_path / "nope.toml"))
    assert res.returncode == 2 and "nope.toml: found no such file" in res.stderr


def test_a_run_that_blows_up_says_so_and_keeps_its_results(tmp_path, monkeypatch, capsys):
    from swarm_mj import cli
    from swarm_mj.errors import RunError
    from swarm_mj.world import World

    real_step = World.step

    def failing_step(self, wheels):
        if self.time > 1.0:
            raise RunError(f"physics blow-up at t={self.time:.2f}s: test")
        real_step(self, wheels)

    monkeypatch.setattr(World, "step", failing_step)
    rc = cli.main(["run", FIG5, "--out", str(tmp_path), "--quiet", "--video",
                   str(tmp_path / "v.mp4")])
    assert rc == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "physics blow-up at t=1.00s" in err[0] and str(tmp_path) in err[0]
    m = json.loads((tmp_path / "metrics.json").read_text())
    assert "physics blow-up" in m["error"] and not m["completed"]
    assert m["sim_time_s"] == pytest.approx(1.0, abs=0.11)  # stopped where it failed
    assert (tmp_path / "final.png").exists() and (tmp_path / "v.mp4").stat().st_size > 0


def test_the_final_picture_costs_no_frame_per_tick(tmp_path, monkeypatch):
    from swarm_mj.observe.final_picture import FinalPictureObserver
    from swarm_mj.sim import Trial

    calls = []
    real_frame = Trial.frame
    monkeypatch.setattr(Trial, "frame", lambda self, info: calls.append(1) or real_frame(
        self, info))
    pic = FinalPictureObserver(tmp_path / "final.png")
    m = run_trial(load_experiment(FIG5, ["stop.max_time=2"]), 0, [pic])
    assert len(calls) == 1  # the last frame only, not 20 ticks' worth
    assert pic._last.step == 20 and m["sim_time_s"] == pytest.approx(2.0)
    assert (tmp_path / "final.png").exists()
