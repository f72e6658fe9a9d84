"""``motion.contact_stop``: a robot's springs do not push it into what its IR sensors touch.

A robot squeezed against a wall or another robot keeps commanding a push into the contact
and rocks in place, so large flocks never come to rest (docs/settling.md). With
``contact_stop`` > 0 the readings below it are contacts, and the command loses what pushes
into them, as a bumper would make it. :func:`~swarm_mj.controller.behaviour.behaviour` calls
this on both motion paths.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from swarm_mj import fpmath

if TYPE_CHECKING:
    from swarm_mj.controller.motion_records import MotionParams


def without_contacts(vel: np.ndarray, ir: np.ndarray, p: MotionParams) -> np.ndarray:
    """Spring commands (M, 2), robot frame, m/s, less what pushes into what the robot
    touches (``motion.contact_stop``): the IR sensors whose reading (``ir`` (M, 8), m) is
    below ``contact_stop`` are contacts, and the command becomes the nearest one with no
    positive component along any contact's direction (the projection onto that cone: the
    command itself, its projection onto one contact's edge, or zero). A robot squeezed
    against a wall or another robot then stops pushing it, as a bumper would make it,
    and keeps only the part of its command that slides along it."""
    vel = np.asarray(vel, dtype=float)
    dirs = np.stack([fpmath.cos(p.ir_angles), fpmath.sin(p.ir_angles)], axis=1)  # (8, 2)
    hit = ir < p.contact_stop  # (M, 8)
    if not hit.any():
        return vel.copy()

    def feasible(v):  # (M, 2) -> (M,): pushes into no contact (to rounding)
        return ~np.any(hit & (fpmath.matmul(v, dirs.T) > 1e-12), axis=1)

    best = np.where(feasible(vel)[:, None], vel, 0.0)
    gap = np.where(feasible(vel), 0.0, np.hypot(vel[:, 0], vel[:, 1]))  # distance to best
    for k in range(len(dirs)):
        comp = fpmath.matvec(vel, dirs[k])
        face = vel - comp[:, None] * dirs[k]
        ok = hit[:, k] & (comp > 0.0) & feasible(face) & (comp < gap)
        best = np.where(ok[:, None], face, best)
        gap = np.where(ok, comp, gap)
    return best
