"""The camera: the poses the robots are told about and the flock centre it reports.

In the paper's simulation a global "camera" gives every robot the direction of the flock's
centre of mass; in the physical set-up ARDebug's ceiling camera tracked every robot and
told each the positions of its neighbours. One unit does both here:

* :class:`Tracker` (``[tracking]``): the positions every robot is told about (its
  neighbours', its own, the flock centre) and the neighbourhood graph come from a ceiling
  camera, as ARDebug's did: true poses plus Gaussian noise of ``position_sigma`` m and
  ``yaw_sigma`` rad, taken at ``rate`` Hz (0 = every control tick) and held in between.
  Draws come from the trial's ``"noise"`` stream.
* :class:`Camera`: the tracker, and the centre searching robots head for
  (``motion.home``): the flock's, the structure's or the recruiters'.
"""

from __future__ import annotations

import numpy as np

from swarm_mj.sim.kernels import mean_xy


class Tracker:
    """Poses as a ceiling camera sees them. ``section``: the validated ``[tracking]``."""

    def __init__(self, section, control_period: float, rng: np.random.Generator):
        self.sigma_pos = float(section.position_sigma)
        self.sigma_yaw = float(section.yaw_sigma)
        self.period = 1.0 / section.rate if section.rate > 0 else 0.0
        self.rng = rng
        self._seen: np.ndarray | None = None
        self._next = 0.0

    @property
    def enabled(self) -> bool:
        return self.sigma_pos > 0.0 or self.sigma_yaw > 0.0 or self.period > 0.0

    def seen(self, t: float, poses: np.ndarray) -> np.ndarray:
        """(N, 3) x, y (m), yaw (rad) as last seen by the camera at or before ``t`` (s)."""
        if not self.enabled:
            return poses
        if self._seen is None or t >= self._next - 1e-9:
            frame = np.asarray(poses, dtype=float).copy()
            if self.sigma_pos > 0.0:
                frame[:, :2] += self.rng.normal(0.0, self.sigma_pos, (len(frame), 2))
            if self.sigma_yaw > 0.0:
                yaw = frame[:, 2] + self.rng.normal(0.0, self.sigma_yaw, len(frame))
                frame[:, 2] = (yaw + np.pi) % (2 * np.pi) - np.pi
            self._seen = frame
            self._next = (self._next + self.period) if self.period else t
            if self._next <= t:  # never fall behind by more than one frame
                self._next = t + self.period
        return self._seen.copy()


class Camera:
    """The tracked poses and the centre the camera reports.

    Args:
        tracker: the :class:`Tracker` of ``[tracking]``.
        home: ``motion.home``: ``"flock"``, ``"structure"`` or ``"recruiters"``.
        faults: the trial's :class:`~swarm_mj.sim.faults.Faults` (dead robots are not
            counted; with ``remove_dead``, not in the flock either).
    """

    def __init__(self, tracker: Tracker, home: str, faults):
        self.tracker, self.home, self.faults = tracker, home, faults

    def seen(self, t: float, poses: np.ndarray) -> np.ndarray:
        """(N, 3) the poses ``poses`` (true, m and rad) as the camera saw them at ``t`` s."""
        return self.tracker.seen(t, poses)

    def centre(self, poses: np.ndarray, inside: np.ndarray, callers: np.ndarray) -> np.ndarray:
        """(2,) the centre the camera reports: mean of the robots in the arena; with
        ``motion.home = "structure"``, of the living robots in the structure (``inside``
        (N,) bool); with ``"recruiters"``, of the recruiting ones (``callers`` (N,) bool:
        in the structure with an open output port), else of the structure."""
        f = self.faults
        home = self.home
        if home == "recruiters" and callers.any():
            return poses[callers, :2].mean(axis=0)
        if home != "flock":
            alive = inside & ~f.dead
            return poses[alive, :2].mean(axis=0) if alive.any() else poses[:, :2].mean(axis=0)
        if f.remove_dead and f.dead.any():
            return poses[~f.dead, :2].mean(axis=0) if not f.dead.all() else np.zeros(2)
        if len(poses) and poses.dtype == np.float64:  # = poses[:, :2].mean(axis=0)
            return mean_xy(poses)
        return poses[:, :2].mean(axis=0)
