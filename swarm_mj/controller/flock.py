"""The motion part (step d) of every robot's controller: springs and search.

Each robot decides from its local view only (what :mod:`swarm_mj.controller.interface`
lists): the positions of its connections relative to itself, whether each is in the
structure and linked to it, its IR ranges, whether a link request reached it, whether the
connected-component flag reached it, and the direction of the flock's centre.
:meth:`FlockController.step` computes it for all robots at once from the bulk arrays the
simulator already has (one Delaunay graph, one ray cast), by the compiled kernels of
:mod:`swarm_mj.controller.motion_kernels` and :mod:`swarm_mj.controller.search_kernels`,
each robot from its own slice;
``tests/controller/test_locality.py`` checks that a robot's wheels depend on its slice only.

Springs (MODEL.md section 5), between robot i and a connection j at distance d, with
unit vector u from i to j: force ``k (d - L) u``. Linked and both in the structure:
``k_att, L_att``; both in the structure, not linked: ``k_rep, L_rep``; otherwise
``springs = "gamma"``: none, ``"delta"``: ``k_rep, L_rep``. Unit mapping: the summed
force F (stiffness x metres) commands the velocity ``gain * F`` (m/s), capped at
``speed_max``; see ``docs/experiments.md``.

Search of free robots (not in the structure): in ``search = "alpha"``, every free robot;
in ``"beta"``, a free robot that did not receive the flag this tick (one that did stays
under the springs). Modes: HOME (drive to the flock centre), FOLLOW (front IR saw
something: turn left, then follow it clockwise keeping it at ``follow_distance`` on the
right-side sensors; lost for ``lost_time``: HOME), WAIT (alpha: a link request arrived:
stand still for ``wait_time`` s, then FOLLOW again).

Call drift (beta, an addition to the paper, off when ``call_drift = 0``): robots with an
open output port emit a "call" whose hop count is flooded over the connections like the
flag; a free robot under the springs also drifts at ``call_drift`` m/s towards its
connection with the lowest call hop count, if that is lower than its own. It brings free
robots to a recruiter that has none among its connections.

Call guidance and follow timeout (additions to the paper, off by default): with
``call_guidance``, HOME heads for the connection with the lowest call hop count when that
is lower than the robot's own, and for the flock centre otherwise; with
``follow_timeout > 0``, a robot that has followed obstacles that long without a link
request LEAVEs: it heads home ignoring its IR for ``leave_time`` s, then HOMEs again.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

import swarm_mj.controller.motion_kernels as mk
import swarm_mj.controller.search_kernels as sk
from swarm_mj import fpmath
from swarm_mj.controller.bending import bend_rows, bend_terms
from swarm_mj.controller.motion_records import (
    FOLLOW,
    HOME,
    LEAVE,
    MODE_NAMES,
    WAIT,
    MotionParams,
    Sensing,
)
from swarm_mj.controller.springs import directed_edges, to_robot_frame


@dataclass
class FlockController:
    """The motion controllers of all N robots, run together by the kernels of
    :mod:`swarm_mj.controller.motion_kernels` and :mod:`swarm_mj.controller.search_kernels`.

    Holds each robot's search state: ``mode`` (N,) int8, ``timer`` (N,) s and
    ``patience`` (N,) s (time followed since the last request).
    """

    params: MotionParams
    n: int
    mode: np.ndarray = field(init=False)
    timer: np.ndarray = field(init=False)
    patience: np.ndarray = field(init=False)
    _records: tuple = field(init=False, repr=False)

    def __post_init__(self):
        self.mode = np.full(self.n, HOME, dtype=np.int8)
        self.timer = np.zeros(self.n)
        self.patience = np.zeros(self.n)
        self._records = self.params.kernel_records()

    def step(self, s: Sensing) -> tuple[np.ndarray, np.ndarray]:
        """One tick for every robot: ``(wheels (N, 2) rad/s, forces (N, 2) world frame)``
        (the forces: each robot's summed spring and bend force, for the observers)."""
        p, n = self.params, self.n
        edges = np.ascontiguousarray(s.edges, dtype=np.int64).reshape(-1, 2)
        if mk.sorted_distinct(edges, n):  # each connection gives its two rows in turn
            pairs, eidx, both_ways = edges, _NO_INTS, True
        else:
            owner, other, eidx = directed_edges(edges, n)
            pairs, both_ways = np.stack([owner, other], axis=1), False
        poses = np.ascontiguousarray(s.poses, dtype=float)
        yaw = poses[:, 2]
        cos, sin = fpmath.cos(yaw), fpmath.sin(yaw)
        bend = _bend_force(s, n, yaw, p)
        calls = _NO_INTS if s.calls is None else np.ascontiguousarray(s.calls, dtype=np.int64)
        drift = _NO_ROWS if s.drift is None else np.ascontiguousarray(s.drift, dtype=float)
        travel = _NO_ROWS if s.travel is None else np.ascontiguousarray(s.travel, dtype=float)
        ir = np.ascontiguousarray(s.ir, dtype=float)
        springs, search = self._records
        force, world_force, driven, xs, ys, speeds = mk.commands(
            poses, cos, sin, pairs, eidx, both_ways, _bools(s.linked), _bools(s.in_structure),
            _bools(s.flags), calls, s.calls is not None,
            _NO_ROWS if bend is None else bend, bend is not None, drift, s.drift is not None,
            travel, s.travel is not None, np.ascontiguousarray(s.centre, dtype=float), ir,
            springs)
        err, back = sk.heading_errors(fpmath.arctan2(ys, xs), driven)
        along = fpmath.cos(err)
        wheels, self.mode, self.timer, self.patience = sk.wheels_and_search(
            driven, err, back, along, speeds, ir, _bools(s.requests),
            np.ascontiguousarray(self.mode, dtype=np.int8),
            np.ascontiguousarray(self.timer, dtype=float),
            np.ascontiguousarray(self.patience, dtype=float),
            _NO_BOOLS if s.undamped is None else _bools(s.undamped), s.undamped is not None,
            search)
        return wheels, world_force


_NO_INTS = np.zeros(0, dtype=np.int64)
_NO_BOOLS = np.zeros(0, dtype=bool)
_NO_ROWS = np.zeros((0, 2))


def _bools(a) -> np.ndarray:
    """``a`` as a contiguous bool array (no copy when it is one)."""
    return np.ascontiguousarray(a, dtype=bool)


def _bend_force(s: Sensing, n: int, yaw: np.ndarray, p: MotionParams) -> np.ndarray | None:
    """(N, 2) summed bend terms on every robot, robot frame (summed per robot in
    :func:`~swarm_mj.controller.bending.bend_rows` order from 0.0), or None without
    bending."""
    if s.bend is None or not p.k_bend > 0.0 or not len(s.bend):
        return None
    who, row, weight = bend_rows(s.bend, n, s.bend_reaction)
    mid, par, chi = s.bend[row].T
    rel_of = [to_robot_frame(s.poses[x, :2] - s.poses[who, :2], yaw[who])
              for x in (par, mid, chi)]
    bt = bend_terms(*rel_of, weight, p.k_bend)
    return np.stack([np.bincount(who, bt[:, 0], minlength=n),
                     np.bincount(who, bt[:, 1], minlength=n)], axis=-1)


# the records live in motion_records.py; importable from here as before
__all__ = ["FlockController", "MotionParams", "Sensing", "HOME", "FOLLOW", "WAIT", "LEAVE",
           "MODE_NAMES", "directed_edges", "to_robot_frame"]
