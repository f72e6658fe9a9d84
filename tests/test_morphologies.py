"""The morphology library in the mobile flock: fixed-seed checks (20-seed statistics are
``make morph-check``), the springs of ``motion.closing_pull``, and closing links under
self-repair."""

from pathlib import Path

import numpy as np

from swarm_mj.config import load_experiment
from swarm_mj.growth import OPEN, load_genome
from swarm_mj.sim import run_trial
from swarm_mj.sim.edges import closing_pull_pairs

EXPERIMENTS = Path(__file__).resolve().parents[1] / "experiments"


def test_ring_closes_in_the_mobile_flock():
    m = run_trial(load_experiment(EXPERIMENTS / "morph_ring.toml"), 0)
    assert m["phenotype"] == "match" and m["completed"]
    ports = [ln["port"] for ln in m["links"]]
    assert ports.count("C") == 1 and ports.count("X") == 5
    # the closing link joins the tip to the seed (robot 0)
    assert [ln["child"] for ln in m["links"] if ln["port"] == "C"] == [0]


def test_star_grows_in_the_mobile_flock():
    m = run_trial(load_experiment(EXPERIMENTS / "morph_star.toml"), 0)
    assert m["phenotype"] == "match" and m["completed"]
    assert sum(ln["parent"] == 0 for ln in m["links"]) == 3  # the hub's three arms


def test_closing_pull_pairs():
    genome = load_genome("ring", {"xN": 4})
    n, p = 5, genome.n_ports
    inside = np.array([True, True, True, True, False])
    in_state = np.full((n, p), 2, dtype=np.int8)  # closed
    out_state = np.full((n, p), 2, dtype=np.int8)
    in_state[0, 1] = OPEN  # the seed's C_in
    out_state[3, 1] = OPEN  # the tip's C_out
    edges = np.array([[0, 2], [0, 4], [1, 2], [2, 3], [0, 3]])
    rows = closing_pull_pairs(edges, inside, in_state, out_state, genome, "structure")
    assert rows[:, :2].tolist() == [[0, 2], [2, 3], [0, 3]]  # not 1-2, not the free 4
    rows = closing_pull_pairs(edges, inside, in_state, out_state, genome, "partners")
    assert rows[:, :2].tolist() == [[0, 3]]


def test_the_ring_stays_closed_with_repair_on():
    # a closing link carries no gradient: with repair on it must still be heard (its
    # recruiter's BEAT) and kept, or the finished ring opens again after the timeout
    cfg = load_experiment(EXPERIMENTS / "morph_ring.toml", ["repair.timeout=3"])
    m = run_trial(cfg, 0)
    assert m["phenotype"] == "match" and m["completed"]
    assert [ln["port"] for ln in m["links"]].count("C") == 1
