"""Whom a recruiter asks first: id order (the default) or by clearance (``recruit_order``)."""

import numpy as np
import pytest

from swarm_mj.config.sections import RecruitSettings
from swarm_mj.growth import Growth, Medium, classify, complete_graph, load_genome
from swarm_mj.growth.recruit_order import clearance_order


def test_clearance_puts_the_free_robot_beyond_a_tip_first():
    # the recruiter at the origin; its parent (in the structure) behind it at -x
    rel = np.array([[0.12, 0.0],    # 0: free, just ahead
                    [-0.12, 0.0],   # 1: the parent
                    [0.35, 0.02],   # 2: free, far ahead
                    [-0.30, 0.10],  # 3: free, behind the parent
                    [0.0, 0.30]])   # 4: in the structure, beside
    inside = np.array([False, True, False, False, True])
    order = clearance_order(rel, inside, np.array([10, 11, 12, 13, 14]))
    # clearances: 0 -> 0.12, 2 -> 0.35, 3 -> 0.21 (to the parent); free robots first
    assert order.tolist() == [12, 13, 10, 14, 11]


def test_clearance_ties_keep_id_order_and_no_anchor_is_its_own():
    rel = np.array([[0.2, 0.0], [-0.2, 0.0], [0.0, 0.2]])
    assert clearance_order(rel, np.zeros(3, bool), np.array([3, 5, 9])).tolist() == [3, 5, 9]
    # a lone structure neighbour is measured against the recruiter only, not itself
    assert clearance_order(rel[:1], np.ones(1, bool), np.array([4])).tolist() == [4]


def _grow(order, pos, xn=2, steps=60):
    genome = load_genome("chain", {"xN": xn})
    n = len(pos)
    gr = Growth(genome, n, Medium(np.random.default_rng(0)),
                recruit=RecruitSettings(order=order))
    graph = complete_graph(n)
    for _ in range(steps):
        gr.step(graph, positions=pos)
        if gr.quiescent(graph):
            break
    assert classify(genome, gr.links(), gr.grad) == "match"
    return gr.links()


def test_seed_asks_the_far_robot_by_clearance_and_the_first_id_by_default():
    pos = np.array([[0.0, 0.0], [0.11, 0.0], [0.30, 0.0], [0.0, 0.2]])
    assert _grow("id", pos)[:, :2].tolist() == [[0, 1]]
    assert _grow("clearance", pos)[:, :2].tolist() == [[0, 2]]


def test_a_chain_grows_outward_by_clearance():
    # agents on a line, ids shuffled; by clearance each tip takes the robot beyond it
    xs = np.array([0.0, 0.45, 0.15, 0.90, 0.30, 0.60, 0.75])
    pos = np.stack([xs, np.zeros_like(xs)], axis=1)
    links = _grow("clearance", pos, xn=3)
    # seed 0 asks 3 (0.90, the farthest); 3 then asks the one farthest from itself and
    # from the seed: 1 (0.45, clearance 0.45) over 5 (0.60, 0.30) and 2 (0.15, 0.15)
    assert links[:, :2].tolist() == [[0, 3], [3, 1]]
    assert _grow("id", pos, xn=3)[:, :2].tolist() == [[0, 1], [1, 2]]


def test_clearance_needs_positions_and_a_known_order():
    genome = load_genome("chain", {"xN": 3})
    gr = Growth(genome, 4, Medium(np.random.default_rng(0)),
                recruit=RecruitSettings(order="clearance"))
    with pytest.raises(ValueError, match="needs positions"):
        gr.step(complete_graph(4))
    with pytest.raises(ValueError, match="recruit.order must be one of"):
        Growth(genome, 4, Medium(np.random.default_rng(0)),
               recruit=RecruitSettings(order="nearest"))


def test_outward_prefers_the_robot_straight_ahead_of_the_parent_to_parent_line():
    from swarm_mj.growth.recruit_order import outward_order

    rel = np.array([[0.12, 0.0],    # 0: free, just ahead
                    [-0.12, 0.0],   # 1: the parent
                    [0.35, 0.25],   # 2: free, far but off to the side
                    [0.30, 0.02],   # 3: free, straight ahead
                    [0.0, 0.30]])   # 4: free, beside
    inside = np.array([False, True, False, False, False])
    ids = np.arange(5)
    # along - |across|: 0 -> 0.12, 2 -> 0.10, 3 -> 0.28, 4 -> -0.30
    assert outward_order(rel, inside, ids, rel[1]).tolist() == [3, 0, 2, 4, 1]
    # the parent drawn to the side instead: the robot beside (4) is now straight ahead
    assert outward_order(rel, inside, ids, np.array([0.0, -0.12])).tolist()[0] == 4
    # no parent: away from the structure robots in view (here the same one)
    assert outward_order(rel, inside, ids).tolist() == [3, 0, 2, 4, 1]
    # nothing to go by: id order, free robots first
    assert outward_order(rel, np.zeros(5, bool), ids).tolist() == [0, 1, 2, 3, 4]


def test_a_chain_grows_straight_on_by_outward_order_and_sideways_by_clearance():
    # outward: the seed (no parent, no structure in view: id order) takes 1, and the tip
    # 1 grows on along seed -> 1 (+x) to 3, straight ahead, not 2 or 4 off to the side.
    # clearance: the seed takes the farthest, 3, then 3 the one with the most room, 4.
    # id order: 1, then 2.
    pos = np.array([[0.0, 0.0], [0.3, 0.0], [0.45, 0.2], [0.6, 0.02], [0.3, 0.35]])
    assert _grow("outward", pos, xn=3)[:, :2].tolist() == [[0, 1], [1, 3]]
    assert _grow("clearance", pos, xn=3)[:, :2].tolist() == [[0, 3], [3, 4]]
    assert _grow("id", pos, xn=3)[:, :2].tolist() == [[0, 1], [1, 2]]


def test_crosses_links_finds_proper_crossings_only():
    from swarm_mj.growth.recruit_order import crosses_links

    # one link from (0.1, -0.1) to (0.1, 0.1), in front of the recruiter at the origin
    a, b = np.array([[0.1, -0.1]]), np.array([[0.1, 0.1]])
    rel = np.array([[0.3, 0.0],     # across the link: crosses
                    [0.05, 0.0],    # short of it: no
                    [0.3, 0.3],     # passes beside its end: no
                    [-0.3, 0.0],    # behind the recruiter: no
                    [0.1, 0.1]])    # ends on its end (touching): no
    assert crosses_links(rel, a, b).tolist() == [True, False, False, False, False]
    assert crosses_links(rel, np.zeros((0, 2)), np.zeros((0, 2))).tolist() == [False] * 5


def test_no_cross_skips_the_robot_behind_a_link_of_the_structure():
    from swarm_mj.growth.recruit_order import without_crossings

    # a chain 1 -> 2 -> 3 -> 4 (tip 4) folded back: the link 1 -> 2 lies between the tip
    # and free robot 5; free robot 6 lies on the open side
    genome = load_genome("chain", {"xN": 5})
    pos = np.array([[0.0, 0.3],    # 0: unused, far
                    [0.2, -0.1],   # 1: seed
                    [0.2, 0.1],    # 2
                    [0.05, 0.15],  # 3
                    [0.0, 0.0],    # 4: the tip, recruiting
                    [0.35, 0.0],   # 5: free, beyond the link 1-2
                    [-0.3, 0.0]])  # 6: free, away from it
    gr = Growth(genome, len(pos), Medium(np.random.default_rng(0)), seed_agent=1,
                recruit=RecruitSettings(order="outward", no_cross=True))
    for k, (p, c) in enumerate([(1, 2), (2, 3), (3, 4)]):
        gr.agent(p).out_links.append((c, 0, k + 1))
        gr.agent(c).in_links.append((p, 0, k + 1))
        gr._in_struct[[p, c]] = True
    gr._links_cache = None
    links = gr.links()

    def no_cross(nbrs, order):
        return without_crossings(4, nbrs, order, links, pos)

    nbrs = np.array([0, 1, 2, 3, 5, 6])
    order = np.array([5, 6, 0])
    assert no_cross(nbrs, order).tolist() == [6, 0]
    # a link with one end among its connections is announced by that end
    assert no_cross(np.array([0, 2, 3, 5, 6]), order).tolist() == [6, 0]
    # a link with neither end among its connections is not known to it
    assert no_cross(np.array([0, 3, 5, 6]), order).tolist() == [5, 6, 0]


def test_a_leg_root_grows_away_from_the_body_ties_in_id_order():
    # a creature's body 0 -> 1 along +x; robot 1 (x_g = 1) roots a leg. Free robots 2
    # (left, +y) and 3 (right, -y) at the same distance; 4 far ahead on the body's line
    genome = load_genome("creature", {"xN": 3, "yN": 2})
    pos = np.array([[0.0, 0.0], [0.12, 0.0], [0.12, 0.15], [0.12, -0.15], [0.40, 0.0]])

    def leg_of(flip):
        p = pos.copy()
        p[:, 1] *= flip
        gr = Growth(genome, len(p), Medium(np.random.default_rng(0)),
                    recruit=RecruitSettings(order="outward"))
        graph = complete_graph(len(p))
        for _ in range(200):
            gr.step(graph, positions=p)
            if gr.quiescent(graph):
                break
        legs = gr.links()[gr.links()[:, 2] == 1]
        return legs[:, :2].tolist()

    # away from the body: 2 and 3 are equally far from it, so the lower id, mirrored or not
    assert leg_of(1) == leg_of(-1) == [[1, 2]]


def test_no_cross_lets_a_recruiter_ask_the_end_of_a_link():
    from swarm_mj.growth.recruit_order import crosses_links

    # a candidate at the end of a link: the new link touches it, does not cross it
    a, b = np.array([[0.2, 0.0]]), np.array([[0.2, 0.3]])
    assert crosses_links(np.array([[0.2, 0.0], [0.2, 0.3]]), a, b).tolist() == [False, False]
