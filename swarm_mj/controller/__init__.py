"""The per-robot controller's motion part: springs, search, wheel speeds.

The growth part (genome, links, gradients) is :mod:`swarm_mj.growth`; the
simulator (:mod:`swarm_mj.sim`) runs both each tick. The controller interface (what a
robot knows and may do) is :mod:`.interface`.

The motion controller's two paths, :mod:`.flock` (all robots at once, the fast path; its
kernels in :mod:`.motion_kernels`) and :mod:`.one_robot` (one robot, the reference), share
:mod:`.motion_records` (parameters, sensing, search modes), :mod:`.springs` (the
per-connection terms) and :mod:`.behaviour` (search and wheel commands). Submodules import
each other, never this package.
"""

from swarm_mj.controller.drive import DriveParams
from swarm_mj.controller.flock import FlockController
from swarm_mj.controller.motion_records import (
    FOLLOW,
    HOME,
    LEAVE,
    WAIT,
    MotionParams,
    Sensing,
)
from swarm_mj.controller.one_robot import RobotView, robot_step, robot_view

__all__ = [
    "DriveParams", "FlockController", "MotionParams", "RobotView", "Sensing", "robot_step",
    "robot_view", "HOME", "FOLLOW", "WAIT", "LEAVE",
]
