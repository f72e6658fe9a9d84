"""Closing links: the genome language, the target graph, the protocol's guarantees."""

import math
import subprocess
import sys

import numpy as np
import pytest

from swarm_mj.errors import UserError
from swarm_mj.growth import (
    Graph,
    Growth,
    Medium,
    classify,
    complete_graph,
    load_genome,
    pruned_delaunay,
    target_structure,
)
from swarm_mj.seeding import trial_rngs

RING = """
[genome]
name = "r"
ports = ["X", "C"]
closing = CLOSING

[parameters]
xN = 4

[initial.seed]
X_in = "closed"
X_out = "open"
C_in = "open"
x_g = 0

[initial.other]
C_in = "CIN"

[[rule]]
when = "x_g >= 0"
do = ["X_out := open if x_g < xN - 1 else closed"]

[[rule]]
when = "x_g == xN - 1"
do = ["c_g := x_g", "C_out := open"]
"""


def ring_file(tmp_path, closing='{ C = "peer == xN - 1" }', c_in="closed"):
    path = tmp_path / "r.toml"
    path.write_text(RING.replace("CLOSING", closing).replace("CIN", c_in))
    return path


def test_closing_table_and_list_forms(tmp_path):
    g = load_genome(ring_file(tmp_path))
    assert list(g.closing) == [1]
    g2 = load_genome(ring_file(tmp_path, closing='["C"]'))
    assert list(g2.closing) == [1]
    assert load_genome("chain").closing == {}


@pytest.mark.parametrize("closing,expected", [
    ('{ Z = "true" }', ["genome.closing.Z", "unknown port type"]),
    ('{ C = "peer + 1" }', ["genome.closing.C", "bool"]),
    ('{ C = "zz == 1" }', ["genome.closing.C", "unknown name 'zz'"]),
    ('["X", "C"]', ["genome.closing", "every port type closing"]),
    ('3', ["genome.closing", "a list of port types"]),
])
def test_bad_closing_is_one_line_naming_the_key(tmp_path, closing, expected):
    with pytest.raises(UserError) as info:
        load_genome(ring_file(tmp_path, closing=closing))
    msg = str(info.value)
    assert len(msg.splitlines()) == 1 and "found" in msg and "expected" in msg
    for part in expected:
        assert part in msg, (part, msg)


def test_ring_target_is_a_cycle_with_one_closing_link():
    t = target_structure(load_genome("ring", {"xN": 5}))
    assert len(t) == 5
    assert t.closing.tolist() == [[4, 0, 1]]  # the tip's C_out -> the seed's C_in
    assert len(t.all_links()) == 5


def test_ladder_target_has_xn_minus_one_closing_links():
    t = target_structure(load_genome("ladder", {"xN": 4}))
    assert len(t) == 8
    assert len(t.links()) == 7 and len(t.closing) == 3


@pytest.mark.parametrize("name,params,size", [
    ("ring", {"xN": 6}, 6), ("star", {"xN": 3}, 10), ("binary_tree", {"d": 3}, 15),
    ("ladder", {"xN": 5}, 10), ("footed_creature", {"xN": 5, "yN": 3}, 11),
    ("comb", {"xN": 4, "yN": 3}, 12)])
def test_preset_target_sizes(name, params, size):
    assert len(target_structure(load_genome(name, params))) == size


def test_underivable_target_is_one_line_error(tmp_path):
    # every agent of the chain accepts the tip: which one it links to depends on the graph
    path = ring_file(tmp_path, closing='["C"]', c_in="open")
    with pytest.raises(UserError) as info:
        target_structure(load_genome(path))
    msg = str(info.value)
    assert str(path) in msg and "genome.closing" in msg and len(msg.splitlines()) == 1
    proc = subprocess.run([sys.executable, "-m", "swarm_mj.cli", "grow", "--genome",
                           str(path), "--agents", "6"], capture_output=True, text=True)
    assert proc.returncode == 2
    assert len(proc.stderr.strip().splitlines()) == 1 and "genome.closing" in proc.stderr


def test_classify_ring_match_partial_invalid():
    g = load_genome("ring", {"xN": 4})
    chain = [[0, 1, 0], [1, 2, 0], [2, 3, 0]]
    grad = np.array([[0, -1], [1, -1], [2, -1], [3, 3]])
    assert classify(g, chain, grad) == "partial"  # the loop is not closed yet
    assert classify(g, chain + [[3, 0, 1]], grad) == "match"
    assert classify(g, chain + [[2, 0, 1]], grad) == "invalid"  # a wrong closing link
    assert classify(g, chain + [[3, 7, 1]], np.vstack([grad] + [[-1, -1]] * 4)) == "invalid"
    assert classify(g, [[0, 1, 0], [1, 0, 1]], grad) == "invalid"  # seed-to-child twice


def grow(name, params, n, kind, seed, loss=0.0, duplicate=0.0, max_steps=4000):
    g = load_genome(name, params)
    target = target_structure(g)
    rngs = trial_rngs(seed)
    if kind == "complete":
        graph = complete_graph(n)
    else:
        side = math.sqrt(n / 4.0)
        graph = pruned_delaunay(rngs["placement"].uniform(0.0, side, size=(n, 2)), 1.0)
    gr = Growth(g, n, Medium(rngs["medium"], loss=loss, duplicate=duplicate))
    for _ in range(max_steps):
        gr.step(graph)
        check_closing_invariants(gr)  # the protocol checks, at every step
        if classify(g, gr.links(), gr.grad, 0, target=target) == "match":
            return gr
    raise AssertionError(f"{name} did not match on {kind} seed {seed} loss {loss}")


PRESETS = [("ring", {"xN": 6}), ("star", {"xN": 3}), ("binary_tree", {"d": 2}),
           ("ladder", {"xN": 4}), ("footed_creature", {"xN": 5, "yN": 3}),
           ("comb", {"xN": 4, "yN": 3})]


@pytest.mark.parametrize("loss", [0.0, 0.3])
@pytest.mark.parametrize("name,params", PRESETS, ids=[p[0] for p in PRESETS])
def test_presets_match_on_complete_graphs(name, params, loss):
    for seed in (0, 1):
        grow(name, params, 25, "complete", seed, loss)


# Pruned Delaunay graphs: a static planar graph leaves a growing tree dead ends, and a loop
# closes only where its two ends are neighbours, so these are placements (seeds) on which
# the shape fits; docs/genome.md gives the rates over many placements.
DELAUNAY = {
    ("ring", 0.0): 5, ("ring", 0.3): 5,
    ("star", 0.0): 1, ("star", 0.3): 1,
    ("binary_tree", 0.0): 2, ("binary_tree", 0.3): 1,
    ("footed_creature", 0.0): 0, ("footed_creature", 0.3): 0,
    ("comb", 0.0): 0, ("comb", 0.3): 0,
    ("ladder", 0.0): 38, ("ladder", 0.3): 38,
}


@pytest.mark.parametrize("loss", [0.0, 0.3])
@pytest.mark.parametrize("name,params", PRESETS, ids=[p[0] for p in PRESETS])
def test_presets_match_on_pruned_delaunay(name, params, loss):
    grow(name, params, 40, "delaunay", DELAUNAY[(name, loss)], loss)


def test_closing_links_carry_no_gradient():
    gr = grow("ladder", {"xN": 4}, 20, "complete", 0)
    g = gr.genome
    c = g.port_names.index("C")
    for j, i, p in gr.links().tolist():
        if p == c:  # c_g is the rail-B position, set by rules on both ends
            assert gr.grad[i, c] == gr.grad[j, c] + 1


def random_graph(rng, n):
    """A random connected-ish graph of n agents: a random spanning path plus extra edges."""
    order = rng.permutation(n)
    edges = list(zip(order[:-1], order[1:], strict=True))
    extra = rng.integers(0, n, size=(int(rng.integers(n, 3 * n)), 2))
    edges += [tuple(e) for e in extra if e[0] != e[1]]
    return Graph(n, np.asarray(edges, dtype=np.int64))


def check_closing_invariants(gr):
    """Symmetric links and capacities (consistency_errors), and no closing link (committed
    or accepted) at an agent outside the structure: the seed or a tree link."""
    assert gr.consistency_errors() == []
    closing = set(gr.genome.closing)
    for i, rec in gr._agents.items():
        tree = any(p not in closing for _, p, _ in rec.in_links) or i == gr.seed_agent
        loops = [p for _, p, _ in rec.in_links + rec.out_links if p in closing]
        pend = rec.pending
        if pend is not None and pend.port in closing:
            loops.append(pend.port)
        if loops:
            assert tree, f"agent {i} has a closing link but no tree link"


def test_closing_protocol_over_1000_random_graphs_with_loss_and_duplication():
    rng = np.random.default_rng(12)
    genomes = [load_genome("ring", {"xN": 3}), load_genome("ladder", {"xN": 2})]
    closed = 0
    for trial in range(1000):
        genome = genomes[trial % 2]
        n = int(rng.integers(4, 8))
        graph = random_graph(rng, n)
        medium = Medium(np.random.default_rng(trial), loss=float(rng.uniform(0.0, 0.4)),
                        duplicate=float(rng.uniform(0.0, 0.3)), latency=(0, 1))
        gr = Growth(genome, n, medium)
        for _ in range(40):
            gr.step(graph)
            check_closing_invariants(gr)
        closed += any(p in genome.closing for _, _, p in gr.links().tolist())
    assert closed > 250  # the checks saw many closing links


# Self-repair (docs/resilience.md) with closing links: no gradient travels along a closing
# link, so the recruiter's BEAT is what the acceptor hears, and a closing link is given up,
# never dissolved over (the acceptor keeps its place in the tree).

def grow_with_repair(name, params, n=12, loss=0.3, timeout=10):
    g = load_genome(name, params)
    target = target_structure(g)
    gr = Growth(g, n, Medium(np.random.default_rng(0), loss=loss), repair_timeout=timeout)
    graph = complete_graph(n)
    for _ in range(2000):
        gr.step(graph)
        if classify(g, gr.live_links(), gr.grad, 0, target=target) == "match":
            return g, target, gr, graph
    raise AssertionError(f"{name} did not match with repair on")


@pytest.mark.parametrize("name,params", [("ring", {"xN": 6}), ("ladder", {"xN": 4})])
def test_closing_links_are_kept_by_repair(name, params):
    g, target, gr, graph = grow_with_repair(name, params)
    for _ in range(300):  # 30 timeouts: a closing link that nobody heard would be gone
        gr.step(graph)
        assert classify(g, gr.live_links(), gr.grad, 0, target=target) == "match"
    assert gr.repair.given_up == 0 and gr.repair.dissolved == 0


def _regrows(g, target, gr, graph, steps=2000):
    events = []
    for _ in range(steps):
        gr.step(graph)
        events += gr.events
        assert gr.consistency_errors() == [] or gr.repair_pending()
        if (classify(g, gr.live_links(), gr.grad, 0, target=target) == "match"
                and not gr.repair_pending()):
            return events
    raise AssertionError("the ring did not close again")


def test_a_dead_tip_gives_up_the_closing_link_and_the_ring_closes_again():
    g, target, gr, graph = grow_with_repair("ring", {"xN": 6}, loss=0.0)
    c = g.port_names.index("C")
    tip = int(next(j for j, i, p in gr.links().tolist() if p == c))
    gr.silence(tip)
    events = _regrows(g, target, gr, graph)
    assert f"repair: 0 gives up link C 0<-{tip}" in events
    assert not any(e.startswith("repair: 0 dissolves") for e in events)  # the seed stays
    assert tip not in gr.live_links()[:, :2]


def test_a_released_closing_link_is_given_up_not_dissolved_over():
    # the tip's parent dies: the tip dissolves and RELEASEs its closing child, the seed
    g, target, gr, graph = grow_with_repair("ring", {"xN": 6}, loss=0.0)
    c = g.port_names.index("C")
    tip = int(next(j for j, i, p in gr.links().tolist() if p == c))
    parent = int(next(j for j, i, p in gr.links().tolist() if i == tip and p != c))
    gr.silence(parent)
    events = _regrows(g, target, gr, graph)
    assert any(e.startswith(f"repair: {tip} dissolves") for e in events)
    assert f"repair: 0 gives up link C 0<-{tip}" in events
    assert not any(e.startswith("repair: 0 dissolves") for e in events)
