"""The stages of a tick, in order: sense, neighbourhood, growth, radio, motion
(:mod:`swarm_mj.sim.motion`), actuate, local stop.

Each stage is a unit with its own state that reads what the stages before it wrote into
the tick's :class:`~swarm_mj.sim.loop.TickState` and writes its own outputs there; the trial
(:class:`~swarm_mj.sim.trial.Trial`) runs them in order and times each (``Trial.timings``).
``before`` names the loop-function hook (:mod:`swarm_mj.sim.loop`) run just before a stage.
"""

from __future__ import annotations

import numpy as np

from swarm_mj.growth import classify, pruned_delaunay
from swarm_mj.growth.retriangulate import DelaunayCache
from swarm_mj.growth.roles import assign_roles
from swarm_mj.sim.edges import NO_CALL, floods, open_pairs_left
from swarm_mj.sim.loop import TickState

#: The robot that starts the structure.
SEED_ROBOT = 0


class Stage:
    """One step of a tick: ``run(s)`` reads and writes the :class:`TickState` ``s``."""

    name = "stage"
    before: str | None = None  # the loop-function hook run before this stage

    def run(self, s: TickState) -> None:
        raise NotImplementedError


class Sense(Stage):
    """The poses as the camera sees them and the IR ranges as the robots read them:
    ``s.poses`` (N, 3), ``s.ir`` (N, 8) m."""

    name = "sense"

    def __init__(self, world, camera, noise):
        self.world, self.camera, self.noise = world, camera, noise

    def run(self, s: TickState) -> None:
        s.poses = self.camera.seen(s.t, self.world.poses)
        s.ir = self.noise.ir(self.world.ir_ranges(), self.world.ir_range)


class Neighbourhood(Stage):
    """The pruned Delaunay graph of the seen positions (edges longer than the cutoff D
    removed), repaired by flips from last tick's: ``s.graph``, ``s.edges`` (E, 2)."""

    name = "neighbourhood"

    def __init__(self, cutoff: float):
        self.cutoff = float(cutoff)
        self.cache = DelaunayCache()

    def run(self, s: TickState) -> None:
        s.graph = pruned_delaunay(s.poses[:, :2], self.cutoff, cache=self.cache)
        s.edges = np.asarray(s.graph.edges, dtype=np.int64).reshape(-1, 2)


class GrowthStep(Stage):
    """The growth protocol of every robot (genome, ports, links, gradients, repair; the
    medium delivers last tick's messages): ``s.links`` (L, 3), ``s.phenotype`` (of the
    living links), and the robots' roles."""

    name = "growth"

    def __init__(self, growth, genome, target):
        self.growth, self.genome, self.target = growth, genome, target
        self.roles = np.zeros(growth.n, dtype=np.int8)
        self.phenotype = "partial"
        self._n_links = -1
        self._closing: np.ndarray | None = None  # (P,) bool: the closing port types

    def run(self, s: TickState) -> None:
        g = self.growth
        g.step(s.graph, positions=s.poses[:, :2])
        s.links = g.links()
        if self.genome.roles:
            self.roles = assign_roles(self.genome, g.grad, g.in_state, g.out_state)
        live = g.live_links()  # the phenotype of the living (= links without faults)
        if len(live) != self._n_links or s.struck:
            self._n_links = len(live)
            self.phenotype = classify(self.genome, live, g.grad, SEED_ROBOT, target=self.target)
        s.phenotype = self.phenotype

    def settled(self, half: np.ndarray) -> bool:
        """No new link can be made: no handshake is half made (``half`` (H, 3)), and no port
        type has both an open output port on a robot in the structure and an open input
        port on a robot outside it -- inside it, for a closing port type -- (or the
        structure is complete)."""
        g = self.growth
        if len(half):
            return False  # a link is being made
        if self.phenotype == "match":
            return True
        if self._closing is None:
            self._closing = np.zeros(g.in_state.shape[1], dtype=bool)
            self._closing[list(self.genome.closing)] = True
        return not open_pairs_left(g.in_structure(), g.silent, g.in_state, g.out_state,
                                   self._closing)


class Radio(Stage):
    """The connected-component flag and the recruiters' call, one hop a tick over the
    connections (not through silent robots): ``s.inside`` (N,), ``s.callers`` (N,)."""

    name = "radio"

    def __init__(self, growth, n: int):
        self.growth = growth
        self.flags = np.zeros(n, dtype=bool)  # (N,) the flag reached the robot
        self.flags[SEED_ROBOT] = True
        self.calls = np.full(n, NO_CALL, dtype=np.int64)  # (N,) call hop counts

    def run(self, s: TickState) -> None:
        g = self.growth
        silent, e = g.silent, s.edges
        radio = e[~(silent[e[:, 0]] | silent[e[:, 1]])] if silent.any() else e
        s.inside = g.in_structure()
        self.flags, self.calls, s.callers = floods(self.flags, self.calls, radio, SEED_ROBOT,
                                                   s.inside, silent, g.out_state)


class Actuate(Stage):
    """The physics for one control period with the wheel speeds ``s.wheels``."""

    name = "actuate"
    before = "pre_actuate"

    def __init__(self, world):
        self.world = world

    def run(self, s: TickState) -> None:
        self.world.step(s.wheels)


class LocalStopStage(Stage):
    """Every robot judges by itself whether it is done
    (:class:`~swarm_mj.controller.local_stop.LocalStop`), from the true positions after
    the physics: ``done`` (N,) bool."""

    name = "local_stop"

    def __init__(self, local_stop, growth, world):
        self.local_stop, self.growth, self.world = local_stop, growth, world
        self.done = np.zeros(growth.n, dtype=bool)

    def run(self, s: TickState) -> None:
        g = self.growth
        self.done = self.local_stop.update(s.edges, s.links, g.in_state, g.out_state,
                                           self.world.poses[:, :2])
