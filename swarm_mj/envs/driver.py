"""The plugin an environment drives the robots through: a batched plugin whose wheel
speeds are the policy's action, set by the environment before each tick."""

from __future__ import annotations

import numpy as np

#: Its dotted path, for an experiment's ``[controller] class``.
DRIVER = "swarm_mj.envs.driver:Driver"


class Driver:
    """Returns ``action`` (N, 2) rad/s, set by the environment, and sends no message."""

    batched = True

    def __init__(self, params, spec, rngs):
        self.spec = spec
        self.action = np.zeros((spec.n_robots, 2))

    def step(self, batch):
        return self.action, ()
