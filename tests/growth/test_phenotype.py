"""Target trees and classification."""

import numpy as np
import pytest

from swarm_mj.errors import UserError
from swarm_mj.growth import classify, load_genome, target_structure
from swarm_mj.growth.genome import compile_genome

X, Y = 0, 1


def creature_5_3():
    """A hand-made grown creature-5-3 on agents 0..8 (body 0,1,2,3,4; legs 1-5-6, 3-7-8)."""
    links = np.array([[0, 1, X], [1, 2, X], [2, 3, X], [3, 4, X], [1, 5, Y], [5, 6, Y],
                      [3, 7, Y], [7, 8, Y]])
    grad = np.array([[0, -1], [1, 0], [2, -1], [3, 0], [4, -1], [-1, 1], [-1, 2], [-1, 1],
                     [-1, 2], [-1, -1]], dtype=np.int32)
    return links, grad


def test_target_sizes():
    assert len(target_structure(load_genome("chain", {"xN": 9}))) == 9
    assert len(target_structure(load_genome("creature", {"xN": 5, "yN": 3}))) == 9
    assert len(target_structure(load_genome("creature", {"xN": 7, "yN": 3}))) == 13
    t = target_structure(load_genome("creature", {"xN": 3, "yN": 7}))  # the T of Fig. 5i
    assert len(t) == 9 and t.depth() == 7
    assert len(target_structure(load_genome("chain", {"xN": 1}))) == 1


def test_match_partial_invalid():
    genome = load_genome("creature")
    links, grad = creature_5_3()
    assert classify(genome, links, grad) == "match"
    perm = np.random.default_rng(0).permutation(len(links))
    assert classify(genome, links[perm], grad) == "match"  # order does not matter
    assert classify(genome, links[:5], grad) == "partial"
    assert classify(genome, np.zeros((0, 3)), grad) == "partial"
    assert classify(genome, links[[0, 4, 5]], grad) == "partial"  # one leg only
    # wrong gradient
    bad = grad.copy()
    bad[2, X] = 5
    assert classify(genome, links, bad) == "invalid"
    # wrong port: the leg on X
    wrong = links.copy()
    wrong[4, 2] = X
    assert classify(genome, wrong, grad) == "invalid"
    # two parents
    assert classify(genome, np.vstack([links, [[2, 5, Y]]]), grad) == "invalid"
    # a component not connected to the seed
    assert classify(genome, links[1:], grad) == "invalid"
    # a cycle
    cyc = np.array([[0, 1, X], [1, 2, X], [2, 1, X]])
    assert classify(genome, cyc, grad) == "invalid"
    # the seed as a child
    assert classify(genome, np.array([[1, 0, X]]), grad) == "invalid"
    # a body longer than the target
    longer = np.vstack([links, [[4, 9, X]]])
    g2 = grad.copy()
    g2[9] = [5, -1]
    assert classify(genome, longer, g2) == "invalid"
    # a complete shape whose non-link gradients are not settled yet is partial, not match
    unsettled = grad.copy()
    unsettled[2, Y] = 0  # agent 2 has no Y link
    assert classify(genome, links, unsettled) == "partial"


def test_unbounded_genome_is_a_user_error():
    data = {"genome": {"name": "inf", "ports": ["X"]},
            "initial": {"seed": {"x_g": 0, "X_in": "closed"}},
            "rule": [{"when": "x_g >= 0", "do": ["X_out := open"]}]}
    genome = compile_genome(data, "inf.toml")
    with pytest.raises(UserError, match="inf.toml.*more than 1000 agents"):
        target_structure(genome, max_nodes=1000)


def test_capacity_two_gives_a_binary_tree():
    data = {"genome": {"name": "bin", "ports": ["X"], "capacity": {"X_out": 2}},
            "parameters": {"depth": 3}, "initial": {"seed": {"x_g": 0, "X_in": "closed"}},
            "rule": [{"when": "x_g >= 0", "do": ["X_out := open if x_g < depth else closed"]}]}
    genome = compile_genome(data, "bin.toml")
    t = target_structure(genome)
    assert len(t) == 1 + 2 + 4 + 8
    links = t.links()
    assert classify(genome, links, t.grad) == "match"
    assert classify(genome, links[:6], t.grad) == "partial"


def test_capacity_two_grows_on_the_engine():
    import numpy as np

    from swarm_mj.growth import Growth, Medium, complete_graph

    data = {"genome": {"name": "bin", "ports": ["X"], "capacity": {"X_out": 2}},
            "parameters": {"depth": 2}, "initial": {"seed": {"x_g": 0, "X_in": "closed"}},
            "rule": [{"when": "x_g >= 0", "do": ["X_out := open if x_g < depth else closed"]}]}
    genome = compile_genome(data, "bin.toml")
    n = 10
    gr = Growth(genome, n, Medium(np.random.default_rng(1), loss=0.2, latency=(0, 1)))
    graph = complete_graph(n)
    for _ in range(3000):
        gr.step(graph)
        assert gr.consistency_errors() == []
        assert (gr.out_count <= 2).all() and (gr.in_count <= 1).all()
        if gr.quiescent(graph):
            break
    assert classify(genome, gr.links(), gr.grad) == "match"
    assert len(gr.links()) == 6
