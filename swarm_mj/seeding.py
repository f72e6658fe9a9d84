"""The one seeding path: ``numpy.random.SeedSequence(seed)`` spawned into named children.

No global random state is used anywhere in swarm_mj. Each consumer asks for its own
child generator by name; the names and their order are fixed here so that adding a new
consumer at the end never changes the streams of the existing ones.
"""

from __future__ import annotations

import numpy as np

from swarm_mj.errors import UserError

#: Fixed order of the child streams spawned from a trial's seed.
STREAMS: tuple[str, ...] = ("arena", "placement", "medium", "noise", "faults", "controller")


def check_seed(seed: object, source: str = "--seed") -> int:
    """Return ``seed`` as a non-negative int, or raise :class:`UserError`."""
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise UserError(source, "", f"{seed!r}", "a non-negative integer")
    return seed


def trial_rngs(seed: int) -> dict[str, np.random.Generator]:
    """Independent PCG64 generators, one per name in :data:`STREAMS`, from one seed."""
    children = np.random.SeedSequence(check_seed(seed)).spawn(len(STREAMS))
    pairs = zip(STREAMS, children, strict=True)
    return {name: np.random.Generator(np.random.PCG64(c)) for name, c in pairs}

