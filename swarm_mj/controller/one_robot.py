"""The reference motion controller of one robot, from its own local view.

:func:`robot_view` cuts robot ``i``'s :class:`RobotView` out of the bulk
:class:`~swarm_mj.controller.flock.Sensing` of a tick (what that robot is allowed to see),
and :func:`robot_step` runs the springs, call drift and search of
:mod:`swarm_mj.controller.flock` for that robot alone, summing in neighbour order as a
robot would. :class:`~swarm_mj.controller.flock.FlockController` computes the same for
every robot at once; ``tests/controller`` checks both agree.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from swarm_mj.controller.behaviour import behaviour
from swarm_mj.controller.bending import bend_rows, bend_terms
from swarm_mj.controller.motion_records import MotionParams, Sensing
from swarm_mj.controller.springs import (
    drift_towards,
    spring_driven,
    spring_terms,
    to_robot_frame,
)


@dataclass
class RobotView:
    """One robot's local view for one tick (robot frame: x forward, y left).

    Attributes:
        rel: (k, 2) positions of its k connections relative to it, m, in neighbour order.
        nbr_in_structure: (k,) bool.
        nbr_linked: (k,) bool, linked to this robot (either direction).
        in_structure: whether this robot is in the structure.
        ir: (8,) IR ranges, m (``ir_range`` = nothing seen).
        request: a link request reached it this tick.
        flag: the connected-component flag reached it this tick.
        centre: (2,) direction of the flock's centre (any length; only its angle is used).
        call: its own call hop count (see module docs; large = no call).
        nbr_call: (k,) its connections' call hop counts.
        bend: (b, 3, 2) for each chain triple it belongs to, the positions of the triple's
            parent, middle and child relative to it, m (:mod:`swarm_mj.controller.bending`).
        bend_weight: (b,) its share of each triple's term (1 = middle, -1/2 = an end, 0 =
            an end without reaction).
        drift: (2,) an extra drift velocity it chose, robot frame, m/s
            (:mod:`swarm_mj.controller.closing_motion`), or None.
        travel: (2,) its travel velocity, robot frame, m/s (``controller.locomotion``),
            or None.
        undamped: its spring commands ignore the drive's deadband (``motion.unfold``).
    """

    rel: np.ndarray
    nbr_in_structure: np.ndarray
    nbr_linked: np.ndarray
    in_structure: bool
    ir: np.ndarray
    request: bool
    flag: bool
    centre: np.ndarray
    call: int = 0
    nbr_call: np.ndarray | None = None
    bend: np.ndarray | None = None
    bend_weight: np.ndarray | None = None
    drift: np.ndarray | None = None
    travel: np.ndarray | None = None
    undamped: bool = False


def robot_view(s: Sensing, i: int, owner, other, edge_index) -> RobotView:
    """The slice of the bulk sensing that robot ``i`` is allowed to see."""
    lo, hi = np.searchsorted(owner, [i, i + 1])
    nbrs = other[lo:hi]
    rel_w = s.poses[nbrs, :2] - s.poses[i, :2]
    yaw = np.full(len(nbrs), s.poses[i, 2])
    return RobotView(
        rel=to_robot_frame(rel_w, yaw),
        nbr_in_structure=s.in_structure[nbrs].copy(),
        nbr_linked=s.linked[edge_index[lo:hi]].copy(),
        in_structure=bool(s.in_structure[i]),
        ir=s.ir[i].copy(),
        request=bool(s.requests[i]),
        flag=bool(s.flags[i]),
        centre=to_robot_frame((s.centre - s.poses[i, :2])[None], s.poses[i, 2:3])[0],
        call=0 if s.calls is None else int(s.calls[i]),
        nbr_call=None if s.calls is None else s.calls[nbrs].copy(),
        bend=None if s.bend is None else _bend_view(s, i)[0],
        bend_weight=None if s.bend is None else _bend_view(s, i)[1],
        drift=None if s.drift is None else to_robot_frame(s.drift[i:i + 1], s.poses[i, 2:3])[0],
        travel=None if s.travel is None else to_robot_frame(s.travel[i:i + 1],
                                                            s.poses[i, 2:3])[0],
        undamped=s.undamped is not None and bool(s.undamped[i]),
    )


def _bend_view(s: Sensing, i: int) -> tuple[np.ndarray, np.ndarray]:
    """Robot ``i``'s chain triples: ((b, 3, 2) parent, middle, child relative to it in its
    frame, (b,) weights), in :func:`~swarm_mj.controller.bending.bend_rows` order."""
    owner, row, weight = bend_rows(s.bend, len(s.poses), s.bend_reaction)
    mine = owner == i
    t = s.bend[row[mine]]
    yaw = np.full(len(t), s.poses[i, 2])
    rel = [to_robot_frame(s.poses[t[:, c], :2] - s.poses[i, :2], yaw) for c in (1, 0, 2)]
    return np.stack(rel, axis=1), weight[mine]


def robot_step(view: RobotView, mode: int, timer: float, p: MotionParams,
               patience: float = 0.0):
    """The reference controller of one robot: ``(wheels (2,), force (2,) robot frame,
    mode, timer, patience)`` from its own view and last search state."""
    k = len(view.rel)
    force = np.zeros(2)
    if k:
        terms = spring_terms(view.rel, np.full(k, view.in_structure), view.nbr_in_structure,
                             view.nbr_linked, p)
        for term in terms:  # summed in neighbour order, as a robot would
            force = force + term
    if view.bend is not None and p.k_bend > 0.0 and len(view.bend):
        bend = np.zeros(2)
        for term in bend_terms(view.bend[:, 0], view.bend[:, 1], view.bend[:, 2],
                               view.bend_weight, p.k_bend):
            bend = bend + term
        force = force + bend
    driven = spring_driven(np.array([view.in_structure]), np.array([view.flag]), p)
    drift = None
    lowest = None  # the connection with the lowest call, if lower than this robot's own
    if view.nbr_call is not None and k and not view.in_structure:
        j = int(np.argmin(view.nbr_call))  # first of the lowest, in neighbour order
        lowest = j if view.nbr_call[j] < view.call else None
    if view.nbr_call is not None and p.call_drift > 0.0:
        drift = np.zeros((1, 2))
        if lowest is not None and driven[0]:
            j = lowest
            drift = drift_towards(view.rel[j:j + 1], np.hypot(*view.rel[j]).reshape(1), p)
    if view.drift is not None:
        drift = view.drift[None] if drift is None else drift + view.drift[None]
    if view.travel is not None:  # locomotion: travel velocity on top of the springs
        drift = (np.zeros((1, 2)) if drift is None else drift) + view.travel[None]
    guide = view.centre[None]
    if p.call_guidance and lowest is not None:
        guide = view.rel[lowest:lowest + 1]
    wheels, new_mode, new_timer, new_patience = behaviour(
        force[None], driven, view.ir[None], np.array([view.request]), view.centre[None],
        np.array([mode], dtype=np.int8), np.array([timer]), p, drift,
        np.array([patience]), guide, np.array([view.undamped]),
    )
    return wheels[0], force, int(new_mode[0]), float(new_timer[0]), float(new_patience[0])
