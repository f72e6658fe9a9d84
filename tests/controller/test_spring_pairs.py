"""Spring pairs: every pair in range (``motion.spring_range``)."""

import numpy as np

from swarm_mj.controller.spring_pairs import pairs_in_range


def test_pairs_in_range_are_every_pair_closer_than_the_cutoff():
    rng = np.random.default_rng(1)
    pos = rng.uniform(0, 1, (40, 2))
    got = pairs_in_range(pos, 0.2).tolist()
    want = [[i, j] for i in range(40) for j in range(i + 1, 40)
            if np.hypot(*(pos[i] - pos[j])) < 0.2]
    assert got == want
    assert pairs_in_range(pos[:1], 0.2).shape == (0, 2)
