"""Seeding: one path, independent named streams, validated seeds."""

import numpy as np
import pytest

from swarm_mj.errors import UserError
from swarm_mj.seeding import STREAMS, trial_rngs


def test_same_seed_same_streams_and_streams_differ():
    a, b = trial_rngs(7), trial_rngs(7)
    for name in STREAMS:
        assert np.array_equal(a[name].random(5), b[name].random(5))
    c = trial_rngs(7)
    assert not np.array_equal(c["arena"].random(5), c["placement"].random(5))


@pytest.mark.parametrize("bad", [-1, 1.5, "3", True, None])
def test_bad_seed_is_a_user_error(bad):
    with pytest.raises(UserError):
        trial_rngs(bad)

