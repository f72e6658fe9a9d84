"""From a commanded planar velocity to differential-drive wheel speeds.

A robot is told a velocity vector ``(vx, vy)`` in its own frame (x forward, y left, m/s).
It drives forward or backward, whichever needs the smaller turn, turns towards the
vector at ``turn_gain * heading_error`` rad/s, and moves along its heading at the
vector's projection onto it. Wheel speeds are saturated together (their ratio, and so
the path's curvature, is kept). Commands slower than ``deadband`` stop the robot, so
that a flock at spring equilibrium comes to rest.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from swarm_mj import fpmath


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


def unicycle_to_wheels(v: np.ndarray, omega: np.ndarray, p: DriveParams) -> np.ndarray:
    """Forward speed ``v`` (m/s) and yaw rate ``omega`` (rad/s), both (N,), to wheel
    speeds (N, 2) ``[left, right]`` in rad/s, scaled down together to the wheel limit."""
    half = 0.5 * p.axle_track
    left, right = (v - omega * half) / p.wheel_radius, (v + omega * half) / p.wheel_radius
    peak = np.maximum(np.abs(left), np.abs(right))  # = np.max over the pair, NaN included
    scale = np.where(peak > p.max_wheel_speed, p.max_wheel_speed / np.maximum(peak, 1e-300), 1.0)
    return np.stack([left * scale, right * scale], axis=-1)


def velocity_to_unicycle(
    vel: np.ndarray, p: DriveParams, reverse: bool | np.ndarray = True,
    deadband: float | np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Velocity commands (N, 2) in the robot frame to ``(v, omega)``, each (N,).

    With ``reverse`` (per robot or for all), a vector behind the robot is followed
    backwards rather than turned around to. A command slower than ``deadband`` (m/s, per
    robot or for all; None = ``p.deadband``) is no motion.
    """
    vx, vy = vel[:, 0], vel[:, 1]
    speed = np.hypot(vx, vy)
    angle = fpmath.arctan2(vy, vx)
    backwards = np.asarray(reverse) & (np.abs(angle) > 0.5 * np.pi)
    err = np.where(backwards, angle - np.copysign(np.pi, angle), angle)
    along = fpmath.cos(err)
    v = np.where(backwards, -speed * along, speed * along)
    omega = p.turn_gain * err
    moving = speed >= (p.deadband if deadband is None else deadband)
    return np.where(moving, v, 0.0), np.where(moving, omega, 0.0)
