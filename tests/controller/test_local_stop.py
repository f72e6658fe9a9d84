"""The robot-local stop: a robot is done when its own view stayed the same for a while."""

import numpy as np

from swarm_mj.controller.local_stop import LocalStop

EDGES = np.array([[0, 1], [1, 2]])
LINKS = np.array([[0, 1, 0]])
CLOSED = np.zeros((3, 2), dtype=np.int8)


def tick(ls, edges=EDGES, links=LINKS, in_state=CLOSED, out_state=CLOSED, pos=None):
    pos = np.array([[0.0, 0.0], [0.2, 0.0], [0.4, 0.0]]) if pos is None else pos
    return ls.update(edges, links, in_state, out_state, pos)


def test_done_after_the_hold_and_only_then():
    ls = LocalStop(3, hold_ticks=3, max_move=0.01)
    done = [tick(ls).copy() for _ in range(4)]
    assert not done[2].any() and done[3].all()  # first tick is a change; then 3 quiet ticks


def test_a_change_restarts_only_the_robots_that_see_it():
    ls = LocalStop(3, hold_ticks=2, max_move=0.01)
    for _ in range(3):
        done = tick(ls)
    assert done.all()
    done = tick(ls, edges=np.array([[0, 1]]))  # robots 1 and 2 lose their connection
    assert done.tolist() == [True, False, False]
    out = CLOSED.copy()
    out[0, 1] = 1
    ls2 = LocalStop(3, hold_ticks=1, max_move=0.01)
    tick(ls2), tick(ls2)
    assert tick(ls2, out_state=out).tolist() == [False, True, True]  # robot 0's port changed
    new_link = np.array([[0, 1, 0], [1, 2, 0]])  # robots 1 and 2 linked
    assert tick(ls2, out_state=out, links=new_link).tolist() == [True, False, False]


def test_drift_counts_as_a_change_but_jitter_does_not():
    ls = LocalStop(3, hold_ticks=2, max_move=0.01)
    base = np.array([[0.0, 0.0], [0.2, 0.0], [0.4, 0.0]])
    tick(ls, pos=base)
    for k in range(4):
        pos = base.copy()
        pos[0, 0] += 0.004 * (-1) ** k  # jitter within 1 cm
        pos[2, 0] += 0.006 * (k + 1)  # robot 2 drifts away
        done = tick(ls, pos=pos)
    assert done[0] and done[1] and not done[2]


def test_the_order_of_connections_and_links_is_no_change_but_a_partner_is():
    """The same sets in another order (connections reversed, links listed the other way
    round) keep every robot quiet; a link over another port to the same partner restarts its
    two ends; the connection 0-1 swapped for 0-2 (the same counts for robot 0) restarts
    all three."""
    ls = LocalStop(3, hold_ticks=2, max_move=0.01)
    links = np.array([[0, 1, 0], [1, 2, 1]])
    for _ in range(3):
        done = tick(ls, links=links)
    assert done.all()
    done = tick(ls, edges=np.array([[1, 2], [1, 0]]), links=links[::-1])
    assert done.all()
    done = tick(ls, links=np.array([[0, 1, 1], [1, 2, 1]]))  # 0-1 over port 1
    assert done.tolist() == [False, False, True]
    ls = LocalStop(3, hold_ticks=1, max_move=0.01)
    tick(ls), tick(ls)
    done = tick(ls, edges=np.array([[0, 2], [1, 2]]))
    assert done.tolist() == [False, False, False]


def test_connections_at_the_edge_of_the_range_do_not_count():
    ls = LocalStop(3, hold_ticks=2, max_move=0.01, near=0.3)
    far = np.array([[0, 1], [1, 2], [0, 2]])  # 0-2 is 0.4 m long: beyond near
    for k in range(3):
        done = tick(ls, edges=far if k % 2 else EDGES)
    assert done.all()
