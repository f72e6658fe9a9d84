"""The handshake, message by message: lost confirmations, timeouts, crossed requests."""

import numpy as np

from swarm_mj.growth import Graph, Growth, Medium, complete_graph, load_genome
from swarm_mj.growth.engine import ABORT, ACCEPT, CONFIRM, REFUSE, REQUEST


class ScriptedMedium(Medium):
    """A medium that drops the messages ``drop(step, msg)`` selects, and records the rest."""

    def __init__(self, drop):
        super().__init__(np.random.default_rng(0))
        self.drop = drop
        self.log = []

    def send(self, step, msg):
        if self.drop(step, msg):
            self.messages_sent += 1
            self.messages_lost += 1
            return
        self.log.append((step, msg.kind, msg.src, msg.dst, msg.rid))
        super().send(step, msg)


def test_lost_confirm_leaves_the_acceptor_pending_then_resolves():
    genome = load_genome("chain", {"xN": 2})
    lost = []

    def drop(step, msg):
        if msg.kind == CONFIRM and not lost:
            lost.append(step)
            return True
        return False

    medium = ScriptedMedium(drop)
    gr = Growth(genome, 2, medium)
    graph = complete_graph(2)
    half_open_seen = False
    for _ in range(30):
        gr.step(graph)
        assert gr.consistency_errors() == []
        if gr.agent(0).out_links and not len(gr.links()):
            half_open_seen = True  # committed at the recruiter, pending at the acceptor
            assert gr.pending()[1].role == "acceptor"
            assert not gr.in_structure()[1]
            assert gr.half_links().tolist() == [[0, 1, 0]]  # each end knows its partner
    assert lost and half_open_seen
    assert gr.links().tolist() == [[0, 1, 0]]
    kinds = [k for _, k, *_ in medium.log]
    assert kinds.count(ACCEPT) >= 2 and kinds.count(CONFIRM) >= 1  # retransmitted, re-confirmed
    assert gr.pending() == {}
    assert gr.half_links().tolist() == []
    assert gr.grad[:, 0].tolist() == [0, 1]


def test_recruiter_timeout_then_late_accept_is_aborted():
    genome = load_genome("chain", {"xN": 2})
    medium = ScriptedMedium(lambda step, msg: msg.kind == ACCEPT and step < 15)
    gr = Growth(genome, 2, medium)
    graph = complete_graph(2)
    for _ in range(60):
        gr.step(graph)
        assert gr.consistency_errors() == []
    log = medium.log
    assert any(k == ABORT and src == 0 for _, k, src, _, _ in log)
    assert gr.links().tolist() == [[0, 1, 0]]
    rid = gr.agent(0).out_links[0][2]
    assert rid > 1  # the first handshake was aborted, a later one made the link
    assert gr.pending() == {}


def test_crossed_requests_one_wins():
    # two recruiters (agents 1 and 2, both in the structure with open X_out) ask agent 3
    genome = load_genome("chain", {"xN": 5})
    medium = ScriptedMedium(lambda step, msg: False)
    gr = Growth(genome, 4, medium, seed_agent=0)
    # make 1 and 2 members by hand-built links on a star: 0-1, 0-2 are not possible with
    # capacity 1, so use two chains: grow 0 -> 1 first, then give 2 its own seed-like state
    graph = Graph(4, [(0, 1), (1, 3), (2, 3)])
    gr.grad[2, 0] = 0
    gr.in_state[2, 0] = 2
    gr.out_state[2, 0] = 0
    gr._in_struct[2] = True  # a second seed, for the race only
    for _ in range(40):
        gr.step(graph)
        assert gr.consistency_errors() == []
    requests_to_3 = {src for _, k, src, dst, _ in medium.log if k == REQUEST and dst == 3}
    refused = {dst for _, k, src, dst, _ in medium.log if k == REFUSE and src == 3}
    assert requests_to_3 == {1, 2}
    assert refused  # the loser was refused
    parents_of_3 = [p for p, c, _ in gr.links().tolist() if c == 3]
    assert len(parents_of_3) == 1
