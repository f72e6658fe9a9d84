"""The growth engine on complete and random Delaunay graphs, with and without a lossy medium."""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from swarm_mj.growth import (
    BUSY,
    Graph,
    Growth,
    Medium,
    classify,
    complete_graph,
    load_genome,
    pruned_delaunay,
    target_structure,
)

SETTINGS = settings(max_examples=25, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])


def grow(genome, n, graph, medium, max_steps=4000, check_every_step=False):
    gr = Growth(genome, n, medium)
    target = target_structure(genome)
    for _ in range(max_steps):
        gr.step(graph)
        if check_every_step:
            assert gr.consistency_errors() == []
            assert classify(genome, gr.links(), gr.grad, target=target) != "invalid"
            assert not (gr.in_count > 1).any() and not (gr.out_count > 1).any()
        if gr.quiescent(graph):
            break
    return gr


@pytest.mark.parametrize("xn", range(2, 13))
def test_chain_completes_on_complete_graph(xn):
    genome = load_genome("chain", {"xN": xn})
    n = len(target_structure(genome)) + 3
    gr = grow(genome, n, complete_graph(n), Medium(np.random.default_rng(xn)))
    assert classify(genome, gr.links(), gr.grad) == "match"
    assert len(gr.links()) == xn - 1
    assert sorted(gr.grad[gr.in_structure(), 0].tolist()) == list(range(xn))


@pytest.mark.parametrize("xn", range(2, 13))
@pytest.mark.parametrize("yn", range(2, 7))
def test_creature_completes_on_complete_graph(xn, yn):
    genome = load_genome("creature", {"xN": xn, "yN": yn})
    size = len(target_structure(genome))
    assert size == xn + (xn // 2) * (yn - 1)  # legs of yN - 1 at the odd body positions
    n = size + 2
    gr = grow(genome, n, complete_graph(n), Medium(np.random.default_rng(0)))
    assert classify(genome, gr.links(), gr.grad) == "match"
    assert gr.in_structure().sum() == size


@SETTINGS
@given(n=st.integers(3, 40), seed=st.integers(0, 10**6), xn=st.integers(2, 6),
       yn=st.integers(2, 4), spread=st.floats(0.5, 3.0))
def test_random_delaunay_never_invalid(n, seed, xn, yn, spread):
    rng = np.random.default_rng(seed)
    pts = rng.uniform(0, spread * np.sqrt(n), size=(n, 2))
    graph = pruned_delaunay(pts, 1.5)
    genome = load_genome("creature", {"xN": xn, "yN": yn})
    gr = grow(genome, n, graph, Medium(rng), check_every_step=True)
    assert gr.quiescent(graph)
    assert classify(genome, gr.links(), gr.grad) in ("match", "partial")


@SETTINGS
@given(n=st.integers(3, 30), seed=st.integers(0, 10**6), xn=st.integers(2, 6),
       yn=st.integers(2, 4), loss=st.sampled_from([0.1, 0.3, 0.5]))
def test_lossy_medium_keeps_links_symmetric_and_resolves(n, seed, xn, yn, loss):
    rng = np.random.default_rng(seed)
    graph = pruned_delaunay(rng.uniform(0, np.sqrt(n), size=(n, 2)), 1.5)
    genome = load_genome("creature", {"xN": xn, "yN": yn})
    medium = Medium(rng, loss=loss, latency=(0, 3), duplicate=0.2)
    gr = Growth(genome, n, medium)
    target = target_structure(genome)
    for _ in range(150):  # lossy phase
        gr.step(graph)
        assert gr.consistency_errors() == []
        assert classify(genome, gr.links(), gr.grad, target=target) != "invalid"
    medium.loss = 0.0  # messages stop being lost: every half-open handshake must resolve
    for _ in range(3000):
        gr.step(graph)
        assert gr.consistency_errors() == []
        if gr.quiescent(graph):
            break
    assert gr.quiescent(graph)
    # only futile requests of recruiters without a free neighbour may remain: no acceptor is
    # pending, so (with the invariants) every link is committed at both ends
    assert all(p.role == "recruiter" for p in gr.pending().values())
    assert classify(genome, gr.links(), gr.grad) in ("match", "partial")


@pytest.mark.parametrize("name,params", [("chain", {"xN": 6}), ("creature", {"xN": 7, "yN": 3})])
def test_lossy_complete_graph_still_matches(name, params):
    genome = load_genome(name, params)
    n = len(target_structure(genome)) + 4
    medium = Medium(np.random.default_rng(3), loss=0.3, latency=(0, 2), duplicate=0.1)
    gr = grow(genome, n, complete_graph(n), medium, max_steps=20000, check_every_step=True)
    assert classify(genome, gr.links(), gr.grad) == "match"
    assert gr.messages_dropped > 0 and gr.messages_sent > gr.messages_dropped


@pytest.mark.parametrize(("name", "repair"), [("creature", 0), ("chain", 6)])
def test_memo_of_the_genome_gives_identical_runs(name, repair, monkeypatch):
    """A step whose agent states are those of the last genome call reuses its output:
    the same run, state for state, as one whose memo is emptied before every step (every
    step evaluates), with a changing graph, a lossy medium and (chain) self-repair
    dissolving agents."""
    genome = load_genome(name)
    calls = [0]
    apply_all = type(genome).apply_all

    def counted(self, *a):
        calls[0] += 1
        return apply_all(self, *a)

    monkeypatch.setattr(type(genome), "apply_all", counted)
    rng = np.random.default_rng(3)
    pts = rng.uniform(0, 6, size=(40, 2))
    graphs = [pruned_delaunay(pts + rng.normal(0, 0.3, pts.shape), 1.5) for _ in range(7)]
    runs, counts = [], []
    for memo in (True, False):
        medium = Medium(np.random.default_rng(5), loss=0.2, latency=(0, 1), duplicate=0.1)
        gr = Growth(genome, 40, medium, repair_timeout=repair)
        calls[0] = 0
        states = []
        for k in range(150):
            if not memo:
                gr._genome_memo = None
            if repair and k == 60:
                gr.silent[np.flatnonzero(gr.in_structure())[1:3]] = True  # two fall silent
            gr.step(graphs[k % 7] if k % 20 < 10 else graphs[0])
            states.append(gr.state_bytes())
        runs.append(states)
        counts.append(calls[0])
    assert runs[0] == runs[1]
    assert counts[1] == 150 and counts[0] < 50, counts  # most steps reused the output


def test_same_seed_same_run_and_links_are_sorted():
    genome = load_genome("creature")
    pts = np.random.default_rng(2).uniform(0, 5, size=(30, 2))
    graph = pruned_delaunay(pts, 1.5)
    hashes = []
    for _ in range(2):
        gr = grow(genome, 30, graph, Medium(np.random.default_rng(9), loss=0.2))
        hashes.append(gr.state_bytes())
        links = gr.links()
        assert links.shape[1] == 3
        assert [tuple(r) for r in links.tolist()] == sorted(tuple(r) for r in links.tolist())
    assert hashes[0] == hashes[1]


def test_requests_received_and_one_new_link_per_agent_per_step():
    genome = load_genome("creature", {"xN": 5, "yN": 3})
    n = 12
    gr = Growth(genome, n, Medium(np.random.default_rng(0)))
    graph = complete_graph(n)
    seen_request = np.zeros(n, dtype=bool)
    for _ in range(400):
        rep = gr.step(graph)
        seen_request |= gr.requests_received
        # latency 0: a parent commits one link per step, its child one step later, so no
        # agent appears twice among the links completed in one step
        per_agent = [a for link in rep.new_links for a in link[:2]]
        assert len(per_agent) == len(set(per_agent))
        if gr.quiescent(graph):
            break
    assert seen_request[gr.in_structure()][1:].all()  # every member was asked once
    # a leg agent never joined the body too: exactly one in-link per member
    children = gr.links()[:, 1]
    assert len(children) == len(set(children.tolist()))


def test_links_are_durable_and_gradients_resume_after_reconnection():
    genome = load_genome("chain", {"xN": 3})
    line = Graph(3, [(0, 1), (1, 2)])
    gr = Growth(genome, 3, Medium(np.random.default_rng(0)))
    for _ in range(40):
        gr.step(line)
    assert gr.links().tolist() == [[0, 1, 0], [1, 2, 0]]
    cut = Graph(3, [(0, 2)])  # both links lose their connection
    gr.grad[1, 0] = 7  # a corrupted upstream value, to watch propagation resume
    for _ in range(10):
        gr.step(cut)
    assert gr.links().tolist() == [[0, 1, 0], [1, 2, 0]]
    assert gr.grad[2, 0] == 2  # no exchange while disconnected
    assert gr.messages_dropped > 0
    for _ in range(5):
        gr.step(line)
    assert gr.grad[:, 0].tolist() == [0, 1, 2]  # resumed: 1 from 0, then 2 from 1
    assert (gr.in_state[1:, 0] == BUSY).all()


def test_events_report_links_and_port_changes():
    genome = load_genome("chain", {"xN": 2})
    gr = Growth(genome, 2, Medium(np.random.default_rng(0)))
    graph = complete_graph(2)
    events = []
    for _ in range(10):
        gr.step(graph)
        events += gr.events
    assert "link X 1<-0" in events
    assert "port 0 X_out open->busy" in events
    assert "port 1 X_in open->busy" in events
    assert "grad 1 x_g -1->1" in events


def test_bad_construction_is_refused():
    genome = load_genome("chain")
    with pytest.raises(ValueError):
        Growth(genome, 0, Medium(np.random.default_rng(0)))
    with pytest.raises(ValueError):
        Growth(genome, 3, Medium(np.random.default_rng(0)), seed_agent=3)
    gr = Growth(genome, 3, Medium(np.random.default_rng(0)))
    with pytest.raises(ValueError):
        gr.step(complete_graph(4))
    with pytest.raises(ValueError):
        Medium(np.random.default_rng(0), loss=1.5)
    with pytest.raises(ValueError):
        Medium(np.random.default_rng(0), latency=(3, 1))


@settings(max_examples=15, deadline=None)
@given(n=st.integers(4, 30), seed=st.integers(0, 10**6), loss=st.sampled_from([0.0, 0.3]))
def test_changing_graph_keeps_invariants(n, seed, loss):
    """Connections appear and disappear every step (as in the mobile runs)."""
    rng = np.random.default_rng(seed)
    genome = load_genome("creature", {"xN": 5, "yN": 3})
    target = target_structure(genome)
    medium = Medium(rng, loss=loss, latency=(0, 2), duplicate=0.1)
    gr = Growth(genome, n, medium)
    pts = rng.uniform(0, np.sqrt(n), size=(n, 2))
    for _ in range(200):
        pts += rng.normal(0, 0.15, size=pts.shape)
        graph = pruned_delaunay(pts, 1.5)
        gr.step(graph)
        assert gr.consistency_errors() == []
        assert classify(genome, gr.links(), gr.grad, target=target) != "invalid"
    medium.loss = 0.0
    graph = pruned_delaunay(pts, 1.5)
    for _ in range(2000):
        gr.step(graph)
        if gr.quiescent(graph):
            break
    # half-open handshakes whose peers are still connected have resolved
    for i, p in gr.pending().items():
        assert p.role == "recruiter" or not graph.has_edge(i, p.peer)
    assert gr.consistency_errors() == []
