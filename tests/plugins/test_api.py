"""The Python API: experiments from files and dicts with overrides, a trial's state as
arrays, observers, and the paper's scenarios through it give the same state_hash."""

import numpy as np
import pytest

import swarm_mj as sm
from swarm_mj.errors import UserError
from swarm_mj.sim.run import run_trial

SMALL = {"genome": {"preset": "chain", "params": {"xN": 3}}, "world": {"n_robots": 3},
         "stop": {"max_time": 20.0}}


def test_import_swarm_mj_stays_cheap():
    import subprocess
    import sys

    code = "import sys, swarm_mj; assert 'swarm_mj.api' not in sys.modules; " \
           "assert 'numpy' not in sys.modules; swarm_mj.load; assert 'swarm_mj.api' in sys.modules"
    assert subprocess.run([sys.executable, "-c", code]).returncode == 0


def test_load_a_file_or_a_dict_with_overrides():
    cfg = sm.load("experiments/fig4_creature.toml", {"world.n_robots": 14})
    assert cfg.world.n_robots == 14
    cfg = sm.load(SMALL, ["motion.k_att=0.5"])
    assert cfg.motion.k_att == 0.5 and cfg.source == "<dict>"
    assert sm.load(cfg, {"world.n_robots": 4}).world.n_robots == 4
    with pytest.raises(UserError, match="<dict>: world.n_robots: found 'x'"):
        sm.load(SMALL, {"world.n_robots": "x"})


def test_a_trials_state_as_arrays():
    sim = sm.Simulation(SMALL, seed=0)
    info = sim.step(5)
    n = sim.n
    assert sim.tick == 5 and sim.t == pytest.approx(0.5)
    assert sim.poses.shape == (n, 3) and sim.velocities.shape == (n, 3)
    assert sim.ir.shape == (n, 8) and sim.wheels.shape == (n, 2)
    assert sim.connections.shape[1] == 2 and sim.links.shape[1] == 3
    assert sim.ports.shape == (n, 1, 2) and sim.gradients.shape == (n, 1)
    assert sim.in_structure.shape == (n,) and sim.messages["sent"] > 0
    assert info.links == len(sim.links)
    out = sim.run()
    assert out["completed"] and out["phenotype"] == "match" and out["links"] == 2


def test_observers_picture_and_video(tmp_path):
    sim = sm.Simulation(SMALL, seed=0)
    sim.video(tmp_path / "v.mp4")
    sim.step(10)
    img = sim.picture(tmp_path / "p.png", size=(400, 300))
    assert img.shape == (300, 400, 3) and img.dtype == np.uint8
    sim.run()
    assert (tmp_path / "v.mp4").stat().st_size > 0 and (tmp_path / "p.png").is_file()


@pytest.mark.parametrize("name", ["fig4_creature", "fig5_creature", "fig5h_chain9",
                                  "fig5i_t3p6"])
def test_the_paper_scenarios_through_the_api_give_the_same_state_hash(name):
    path = f"experiments/{name}.toml"
    from swarm_mj.config import load_experiment

    before = run_trial(load_experiment(path), 0)["state_hash"]
    assert sm.Simulation(path, 0).run()["state_hash"] == before
    assert sm.run(path, 0)["state_hash"] == before


def test_a_sweep_is_a_dataframe():
    table = sm.sweep(SMALL, seeds=[0, 1], grid={"motion.k_att": [0.5, 1.0]})
    assert list(table["motion.k_att"]) == [0.5, 0.5, 1.0, 1.0]
    assert list(table["seed"]) == [0, 1, 0, 1] and set(table["status"]) == {"ok"}
