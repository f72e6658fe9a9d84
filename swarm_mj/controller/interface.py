"""The controller interface: what one robot knows and what it may do, each tick.

**What a robot knows** (its local view): the positions of its connections relative to
itself (range and bearing, as the physical set-up's camera told them), whether each is in
the structure and linked to it, its eight IR ranges, whether a link request, the
connected-component flag and which recruiters' calls reached it over the radio, the
direction of the centre the camera reports, and its own links and ports (the growth
protocol's per-robot state, :mod:`swarm_mj.growth`).

**What it may do**: set its two wheel speeds, and send messages: the growth protocol's
(requests, confirmations, gradients), which :mod:`swarm_mj.growth` runs as a service for
every robot when the experiment has a genome, and the flag and the calls the radio stage
floods (:class:`~swarm_mj.sim.stages.Radio`).

The simulator computes shared things in bulk (one Delaunay graph, one batched ray cast)
and hands a controller all robots' views at once, as one
:class:`~swarm_mj.controller.motion_records.Sensing` from which every robot's view is a slice
(its own rows, and the rows of its connections). An implementation of
:class:`Controller` must decide each robot's wheels from that robot's slice only;
``tests/controller/test_locality.py`` checks this for every implementation listed there.
The paper's controller (springs and search) is
:class:`~swarm_mj.controller.flock.FlockController`.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from swarm_mj.controller.motion_records import Sensing


@runtime_checkable
class Controller(Protocol):
    """A controller of N robots, vectorised over them."""

    def step(self, s: Sensing) -> tuple[np.ndarray, np.ndarray]:
        """One tick: ``(wheels, forces)``, wheel speeds (N, 2) rad/s (left, right) and
        what drove each robot (N, 2) (the paper's controller: its spring force, world
        frame; for the observers only)."""
        ...
