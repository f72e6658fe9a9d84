"""The per-robot controller's motion part: springs, search, wheel speeds.

The growth part (genome, links, gradients) is :mod:`swarm_mj.growth`; the
simulator (:mod:`swarm_mj.sim`) runs both each tick. The controller interface (what a
robot knows and may do) is :mod:`.interface`.

The motion controller is :mod:`.flock` (all robots at once; its kernels, the springs,
search and wheel commands, in :mod:`.motion_kernels` and :mod:`.search_kernels`), with
:mod:`.motion_records` (parameters, sensing, search modes) and :mod:`.springs`
(connections in the robots' frames). Submodules import each other, never this package.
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

__all__ = [
    "DriveParams", "FlockController", "MotionParams", "Sensing", "HOME", "FOLLOW", "WAIT",
    "LEAVE",
]
