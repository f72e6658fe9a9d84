"""Example plugin: aggregation. A robot with connections drives to their centroid; one
without wanders (straight on, a new random heading now and then) and turns away from
what its IR sees ahead. Measure: the largest cluster's share of the robots (robots closer
than two diameters joined), ``make controllers-check``."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from swarm_mj.plugins.base import Plugin


class Aggregation(Plugin):
    @dataclass(frozen=True)
    class Params:
        speed: float = 0.1  # m/s, top forward speed
        gain: float = 1.0  # 1/s, forward speed per metre to the centroid
        turn_gain: float = 3.0  # rad/s per rad of bearing
        close: float = 0.14  # m: a connection this close in front holds the robot back

    def step(self, view):
        p = self.params
        if len(view.rel):
            aim = view.rel.mean(axis=0)
            nearest = np.hypot(*view.rel.T)
            ahead = (view.rel[:, 0] > 0) & (nearest < p.close)
            forward = 0.0 if ahead.any() else min(p.speed, p.gain * np.hypot(*aim))
        else:  # alone: wander, away from what the IR sees
            if self.rng.random() < 0.02:
                self.heading = self.rng.uniform(-np.pi, np.pi)
            aim = np.array([np.cos(self.heading), np.sin(self.heading)])
            forward = p.speed
        bearing = np.arctan2(aim[1], aim[0])
        blocked = view.ir < self.spec.ir_range * 0.999
        if blocked.any() and not len(view.rel):
            bearing = -np.sign(np.sin(self.spec.ir_angles[blocked].mean()) or 1.0) * np.pi / 2
        if abs(bearing) > np.pi / 2:
            forward = 0.0
        return self.drive(forward, p.turn_gain * bearing), ()

    heading = 0.0
