"""From a commanded planar velocity to differential-drive wheel speeds.

A robot is told a velocity vector ``(vx, vy)`` in its own frame (x forward, y left, m/s).
It drives forward or backward, whichever needs the smaller turn, turns towards the
vector at ``turn_gain * heading_error`` rad/s, and moves along its heading at the
vector's projection onto it. Wheel speeds are saturated together (their ratio, and so
the path's curvature, is kept). Commands slower than ``deadband`` stop the robot, so
that a flock at spring equilibrium comes to rest. The conversion is
:func:`swarm_mj.controller.search_kernels.wheels_and_search`'s; this module holds the
drive's parameters.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class DriveParams:
    """Robot geometry and drive limits.

    Attributes:
        wheel_radius: m.
        axle_track: distance between the wheels, m.
        max_wheel_speed: rad/s.
        turn_gain: yaw rate per radian of heading error, 1/s.
        deadband: commanded speeds below this stop the robot, m/s.
    """

    wheel_radius: float
    axle_track: float
    max_wheel_speed: float
    turn_gain: float
    deadband: float
