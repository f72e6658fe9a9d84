"""Shape figures: link crossings, chain extension, link lengths."""

import numpy as np
import pytest

from swarm_mj.sim.shape import chains, extension, link_crossings, shape_metrics


def test_crossing_links_are_counted_once_and_shared_ends_never():
    pos = np.array([[0, 0], [1, 1], [0, 1], [1, 0], [2, 2]], dtype=float)
    x = np.array([[0, 1, 0], [2, 3, 0]])  # the two diagonals of a square
    assert link_crossings(pos, x) == 1
    assert link_crossings(pos, np.array([[0, 1, 0], [1, 4, 0]])) == 0  # share robot 1
    assert link_crossings(pos, np.array([[0, 2, 0], [3, 1, 0]])) == 0  # parallel sides
    assert link_crossings(pos, np.zeros((0, 3))) == 0


def test_crossings_match_a_brute_force_count():
    rng = np.random.default_rng(0)
    pos = rng.uniform(0, 1, (30, 2))
    links = np.array([(i, j, 0) for i, j in rng.integers(0, 30, (40, 2)) if i != j])

    def crosses(a, b, c, d):
        o = lambda p, q, r: np.sign((q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]))  # noqa: E731
        return o(a, b, c) * o(a, b, d) < 0 and o(c, d, a) * o(c, d, b) < 0

    brute = sum(crosses(pos[p], pos[q], pos[r], pos[s])
                for k, (p, q, _) in enumerate(links) for r, s, _ in links[k + 1:]
                if len({p, q, r, s}) == 4)
    assert link_crossings(pos, links) == brute


def test_chains_of_a_creature_follow_each_port():
    # body 0 -> 1 -> 2 -> 3 on port 0; legs 1 -> 4 -> 5 and 3 -> 6 on port 1
    links = np.array([[0, 1, 0], [1, 2, 0], [2, 3, 0], [1, 4, 1], [4, 5, 1], [3, 6, 1]])
    assert [c.tolist() for c in chains(links, 0)] == [[0, 1, 2, 3]]
    assert [c.tolist() for c in chains(links, 1)] == [[1, 4, 5], [3, 6]]


def test_extension_is_one_when_straight_and_small_when_folded():
    straight = np.array([[0, 0], [1, 0], [2, 0]], dtype=float)
    folded = np.array([[0, 0], [1, 0], [0.1, 0]], dtype=float)
    chain = np.array([0, 1, 2])
    assert extension(straight, chain) == pytest.approx(1.0)
    assert extension(folded, chain) == pytest.approx(0.1 / 1.9)


def test_shape_metrics_of_an_open_creature():
    pos = np.array([[0, 0], [0.1, 0], [0.2, 0], [0.3, 0], [0.1, 0.1], [0.1, 0.2], [0.3, 0.1]])
    links = np.array([[0, 1, 0], [1, 2, 0], [2, 3, 0], [1, 4, 1], [4, 5, 1], [3, 6, 1]])
    m = shape_metrics(pos, links, ("X", "Y"), L_att=0.1, cutoff=0.15)
    assert m["link_crossings"] == 0 and m["body_extension"] == pytest.approx(1.0)
    assert m["extension"]["Y"] == {"chains": 1, "median": 1.0, "min": 1.0, "longest": 1.0}
    assert m["link_length_m"] == {"min": 0.1, "median": 0.1, "max": 0.1}
    assert m["link_length_over_L_att"] == pytest.approx(1.0) and m["links_beyond_cutoff"] == 0
    empty = shape_metrics(pos, np.zeros((0, 3)), ("X", "Y"), 0.1, 0.15)
    assert empty["body_extension"] is None and empty["link_length_m"] is None
