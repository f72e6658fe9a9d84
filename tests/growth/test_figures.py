"""The paper's static examples, replayed step by step: Fig. 2 (chain) and Fig. 3 (creature)."""

import numpy as np

from swarm_mj.growth import (
    ACCEPTING,
    BUSY,
    CLOSED,
    INTEGRATED,
    OPEN,
    RECRUITING,
    Graph,
    Growth,
    Medium,
    classify,
    load_genome,
)


def one_indexed_graph(n, edges):
    return Graph(n, [(a - 1, b - 1) for a, b in edges])


def links_1(gr):
    return {(int(p) + 1, int(c) + 1, int(k)) for p, c, k in gr.links()}


def step_until_link(gr, graph, limit=50):
    for _ in range(limit):
        rep = gr.step(graph)
        assert gr.consistency_errors() == []
        if rep.new_links:
            gr.step(graph)  # the new member's genome runs once (its colour in the figure)
            return rep.new_links
    raise AssertionError("no link made")


def test_fig2_chain_of_four():
    genome = load_genome("chain", {"xN": 4})
    # agents 1..4, seed = agent 1 (index 0); 1-4 is a connection the seed never uses
    graph = one_indexed_graph(4, [(1, 3), (3, 2), (2, 4), (1, 4)])
    gr = Growth(genome, 4, Medium(np.random.default_rng(0)), seed_agent=0)
    # (a) initial state
    assert gr.grad[:, 0].tolist() == [0, -1, -1, -1]
    assert gr.in_state[0, 0] == CLOSED and gr.out_state[0, 0] == OPEN
    assert (gr.in_state[1:, 0] == OPEN).all() and (gr.out_state[1:, 0] == CLOSED).all()
    assert gr.robot_state().tolist() == [RECRUITING, ACCEPTING, ACCEPTING, ACCEPTING]
    # (b) 1 and 3 link, x_g(3) = 1
    assert step_until_link(gr, graph) == [(0, 2, 0)]
    assert gr.grad[:, 0].tolist() == [0, -1, 1, -1]
    assert gr.out_state[0, 0] == BUSY and gr.in_state[2, 0] == BUSY
    assert gr.out_state[2, 0] == OPEN
    assert gr.robot_state().tolist() == [INTEGRATED, ACCEPTING, RECRUITING, ACCEPTING]
    # (c) 3 recruits 2
    assert step_until_link(gr, graph) == [(2, 1, 0)]
    assert gr.grad[:, 0].tolist() == [0, 2, 1, -1]
    assert gr.robot_state().tolist() == [INTEGRATED, RECRUITING, INTEGRATED, ACCEPTING]
    # (d) 2 recruits 4, whose x_g = 3 = xN - 1 closes its X_out: the chain ends
    assert step_until_link(gr, graph) == [(1, 3, 0)]
    assert gr.grad[:, 0].tolist() == [0, 2, 1, 3]
    assert gr.out_state[3, 0] == CLOSED
    assert gr.robot_state().tolist() == [INTEGRATED] * 4
    assert links_1(gr) == {(1, 3, 0), (3, 2, 0), (2, 4, 0)}
    assert classify(genome, gr.links(), gr.grad) == "match"
    assert gr.quiescent(graph)


def test_fig3_creature_5_3():
    genome = load_genome("creature", {"xN": 5, "yN": 3})
    X, Y = 0, 1
    # tree connections of the figure plus two the genome must ignore (2-8, 7-8: leg tips and
    # the body end never recruit)
    graph = one_indexed_graph(9, [(1, 9), (9, 3), (9, 4), (3, 5), (4, 2), (5, 7), (5, 6),
                                  (6, 8), (2, 8), (7, 8)])
    gr = Growth(genome, 9, Medium(np.random.default_rng(0)), seed_agent=0)
    seen_a = False
    for _ in range(80):
        gr.step(graph)
        assert gr.consistency_errors() == []
        phen = classify(genome, gr.links(), gr.grad)
        assert phen in ("partial", "match")
        if links_1(gr) == {(1, 9, X), (9, 3, X), (9, 4, Y), (3, 5, X)}:
            seen_a = True  # (a): 9 recruited 3 on X and 4 on Y, the body continued with 5
            assert gr.grad[8].tolist() == [1, 0]  # agent 9: x_g = 1, y_g = 0
            assert gr.grad[3].tolist() == [-1, 1]  # agent 4: first leg agent
        if gr.quiescent(graph):
            break
    assert seen_a
    assert phen == "match"
    # (b): 5 body agents (x_g 0..4) and two legs of two at x_g = 1 and 3
    assert links_1(gr) == {(1, 9, X), (9, 3, X), (9, 4, Y), (3, 5, X), (4, 2, Y), (5, 6, X),
                           (5, 7, Y), (7, 8, Y)}
    x, y = gr.grad[:, X], gr.grad[:, Y]
    assert sorted(x[x >= 0].tolist()) == [0, 1, 2, 3, 4]
    assert sorted(y[y > 0].tolist()) == [1, 1, 2, 2]
    assert (gr.robot_state() == INTEGRATED).all()
    assert not (gr.out_state == OPEN).any()
