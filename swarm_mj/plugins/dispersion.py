"""Example plugin: dispersion. A robot drives away from its connections closer than
``spacing`` (their inverse-square push summed), turns away from what its IR sees, and
stops once none is closer. Measure: the share of the robots whose nearest neighbour is at
least ``spacing`` x 0.9 away, ``make controllers-check``."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from swarm_mj import fpmath
from swarm_mj.plugins.base import Plugin


class Dispersion(Plugin):
    @dataclass(frozen=True)
    class Params:
        spacing: float = 0.4  # m: the distance a robot keeps from every connection
        speed: float = 0.1  # m/s, top forward speed
        turn_gain: float = 3.0  # rad/s per rad of bearing

    def step(self, view):
        p = self.params
        d = np.hypot(*view.rel.T) if len(view.rel) else np.zeros(0)
        near = d < p.spacing
        blocked = view.ir < self.spec.ir_range * 0.999
        if not near.any() and not blocked.any():
            return np.zeros(2), ()
        dn = d[near]
        push = -(view.rel[near] / (dn * dn * dn)[:, None]).sum(axis=0) if near.any() else 0.0
        if blocked.any():  # a wall or an obstacle: away from it
            ang = self.spec.ir_angles[blocked]
            push = push - 400.0 * np.array([fpmath.cos(ang).sum(), fpmath.sin(ang).sum()])
        bearing = float(fpmath.arctan2(push[1], push[0]))
        forward = p.speed * max(0.0, fpmath.cos(bearing))
        return self.drive(forward, p.turn_gain * bearing), ()
