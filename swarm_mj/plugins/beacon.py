"""Example plugin: a leader's beacon, flooded over the radio, that the flock follows.

The leader (``leader`` id) drives a slow circle and sends hop count 0 to its connections
every tick; every other robot keeps the lowest hop count it heard in the last
``memory`` s (and who sent it), sends that count + 1 on, and drives towards that sender
while it is farther than ``follow`` m (backing off from connections closer than ``keep``);
a robot without a guide among its connections closes in on their centroid.
Messages go over the radio medium, with its loss and latency. Measure: the share of the
robots within ``make controllers-check``'s radius of the leader at the end."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from swarm_mj import fpmath
from swarm_mj.plugins.base import Plugin


class Beacon(Plugin):
    @dataclass(frozen=True)
    class Params:
        leader: int = 0  # the leader's id
        leader_speed: float = 0.03  # m/s
        leader_turn: float = 0.03  # rad/s: the leader's circle (radius 1 m)
        speed: float = 0.1  # m/s, the followers' top speed
        follow: float = 0.2  # m: a follower closes in on its guide to this distance
        keep: float = 0.16  # m: and backs off from connections closer than this
        memory: float = 1.0  # s: how long a heard hop count is kept
        turn_gain: float = 3.0  # rad/s per rad of bearing

    hop, guide, heard = None, -1, -1e9

    def step(self, view):
        p = self.params
        if view.id == p.leader:
            return self.drive(p.leader_speed, p.leader_turn), [(None, 0)]
        for sender, hop in view.messages:  # the lowest hop count heard, and from whom
            if self.hop is None or hop < self.hop or view.t - self.heard > p.memory \
                    or sender == self.guide:
                self.hop, self.guide, self.heard = hop, sender, view.t
        if self.hop is not None and view.t - self.heard > p.memory:
            self.hop, self.guide = None, -1  # the beacon is lost
        out = [] if self.hop is None else [(None, self.hop + 1)]
        d = np.hypot(*view.rel.T) if len(view.rel) else np.zeros(0)
        aim, forward = np.zeros(2), 0.0
        at = np.flatnonzero(view.nbr_id == self.guide)
        if len(at) and d[at[0]] > p.follow:
            aim, forward = view.rel[at[0]], p.speed
        elif not len(at) and len(d) and d.min() > p.follow:  # no guide: keep with the flock
            aim, forward = view.rel.mean(axis=0), p.speed
        close = d < p.keep
        if close.any():  # too close to a connection: back away from it
            aim = -view.rel[close].sum(axis=0)
            forward = p.speed * 0.5
        if not forward:
            return np.zeros(2), out
        bearing = float(fpmath.arctan2(aim[1], aim[0]))
        return self.drive(forward * max(0.0, fpmath.cos(bearing)), p.turn_gain * bearing), out
