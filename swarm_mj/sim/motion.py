"""The motion stage: the built-in controller's inputs, assembled from the tick's state,
and its wheel speeds.

The paper's controller (springs and search, :class:`~swarm_mj.controller.FlockController`)
is vectorised over the robots: the stage hands it one :class:`~swarm_mj.controller.Sensing`
from which every robot's local view is a slice. Here the stage chooses the spring pairs
(connections, or every pair within D with ``motion.spring_range``), ties half-made and
closing links like links, and adds the closing partners' make-way drift; loop functions
add a goal's travel velocities and the unfolding flags (``s.travel``, ``s.unfolding``,
``s.straightening``, in ``pre_motion``).
Writes ``s.half``, ``s.wheels`` (N, 2) rad/s (with the wheels' noise) and ``s.forces``.
"""

from __future__ import annotations

import numpy as np

from swarm_mj.controller import Sensing
from swarm_mj.controller.bending import chain_triples
from swarm_mj.controller.closing_motion import closing_partners, make_way
from swarm_mj.controller.spring_pairs import pairs_in_range
from swarm_mj.sim.edges import closing_pull_pairs, spring_edges
from swarm_mj.sim.loop import TickState
from swarm_mj.sim.stages import Stage


class Motion(Stage):
    """Springs and search of every robot: wheel speeds from the robots' local views.

    Args:
        motion: the validated ``[motion]`` section; cutoff: D, m.
        genome, growth: the trial's; radio: its :class:`~swarm_mj.sim.stages.Radio` (the
            flags and calls the robots received); camera: its
            :class:`~swarm_mj.sim.camera.Camera` (the centre); controller: the
            :class:`~swarm_mj.controller.FlockController`; noise: its
            :class:`~swarm_mj.sim.noise.SensorNoise` (wheel noise).
    """

    name = "motion"
    before = "pre_motion"

    def __init__(self, motion, cutoff: float, genome, growth, radio, camera, controller,
                 noise):
        self.genome, self.growth, self.radio, self.camera = genome, growth, radio, camera
        self.controller, self.noise = controller, noise
        self.params = controller.params
        self.n = growth.n
        self.cutoff = float(cutoff)
        self.closing_pull = motion.closing_pull
        self.spring_range = bool(motion.spring_range)
        self.make_way_speed = float(motion.closing_make_way)
        self.sends_calls = self.params.call_drift > 0.0 or self.params.call_guidance

    def run(self, s: TickState) -> None:
        g, poses, edges, links, inside = self.growth, s.poses, s.edges, s.links, s.inside
        # a half-made link (the recruiter committed, its CONFIRM not yet through) holds
        # its two robots together like a link, so that the handshake can finish
        half = s.half = g.half_links()
        tied = np.concatenate([links, half]) if len(half) else links
        if self.closing_pull != "off" and self.genome.closing:
            tied = np.concatenate([tied, closing_pull_pairs(
                edges, inside, g.in_state, g.out_state, self.genome, self.closing_pull)])
        moving_inside = inside  # (read only from here on)
        if len(half):
            moving_inside = inside.copy()
            moving_inside[half[:, 1]] = True
        near = pairs_in_range(poses[:, :2], self.cutoff) if self.spring_range else edges
        springs, linked = spring_edges(near, tied, self.n)
        sensing = Sensing(
            poses=poses, edges=springs, linked=linked, in_structure=moving_inside, ir=s.ir,
            requests=np.asarray(g.requests_received, dtype=bool), flags=self.radio.flags,
            centre=self.camera.centre(poses, inside, s.callers),
            calls=self.radio.calls if self.sends_calls else None,
            bend=(chain_triples(links) if self.params.k_bend > 0.0
                  and (s.straightening or not s.unfolding) else None),
            drift=self._make_way(poses, edges, inside),
            travel=s.travel,
            undamped=moving_inside if s.unfolding else None,
            bend_reaction=not s.straightening,
        )
        wheels, s.forces = self.controller.step(sensing)
        s.wheels = self.noise.wheels(wheels)

    def _make_way(self, poses: np.ndarray, edges: np.ndarray, inside: np.ndarray):
        """(N, 2) world-frame drifts of ``motion.closing_make_way``, or None when off
        (:mod:`swarm_mj.controller.closing_motion`)."""
        if self.make_way_speed <= 0.0 or not self.genome.closing:
            return None
        g = self.growth
        pairs = closing_partners(self.genome, inside & ~g.silent, g.grad, g.in_state,
                                 g.out_state)
        return make_way(poses[:, :2], edges, pairs, self.make_way_speed)
