"""Example plugin: aggregation. A robot with connections drives to their centroid, nudged
towards the flock's centre the camera reports (``centre_pull``: what lets two separate
clusters drift together), and holds back behind a connection close ahead; one without
connections wanders (straight on, a new random heading now and then) and turns away from
what its IR sees. Measure: the largest cluster's share of the robots (robots closer than
two diameters joined), ``make controllers-check``."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from swarm_mj import fpmath
from swarm_mj.plugins.base import Plugin


class Aggregation(Plugin):
    @dataclass(frozen=True)
    class Params:
        speed: float = 0.1  # m/s, top forward speed
        gain: float = 1.0  # 1/s, forward speed per metre to the centroid
        turn_gain: float = 3.0  # rad/s per rad of bearing
        close: float = 0.14  # m: a connection this close in front holds the robot back
        centre_pull: float = 0.1  # m: the camera's centre direction, added to the aim

    def step(self, view):
        p = self.params
        if len(view.rel):
            aim = view.rel.mean(axis=0) + p.centre_pull * _unit(view.centre)
            ahead = np.abs(view.rel[:, 1]) < p.close / 2  # a connection straight ahead,
            ahead &= (view.rel[:, 0] > 0) & (view.rel[:, 0] < p.close)  # close: hold back
            forward = 0.0 if ahead.any() else min(p.speed, p.gain * np.hypot(*aim))
        else:  # alone: wander, away from what the IR sees
            if self.rng.random() < 0.02:
                self.heading = self.rng.uniform(-np.pi, np.pi)
            aim = np.array([fpmath.cos(self.heading), fpmath.sin(self.heading)])
            forward = p.speed
        bearing = fpmath.arctan2(aim[1], aim[0])
        blocked = view.ir < self.spec.ir_range * 0.999
        if blocked.any() and not len(view.rel):
            bearing = -np.sign(fpmath.sin(self.spec.ir_angles[blocked].mean()) or 1.0) * np.pi / 2
        if abs(bearing) > np.pi / 2:
            forward = 0.0
        return self.drive(forward, p.turn_gain * bearing), ()

    heading = 0.0


def _unit(v: np.ndarray) -> np.ndarray:
    n = np.hypot(*v)
    return v / n if n > 0 else v
