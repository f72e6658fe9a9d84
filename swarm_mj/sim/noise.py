"""Sensor and actuator noise. Draws come from the trial's ``"noise"`` stream (shared with
the tracking camera, :class:`swarm_mj.sim.camera.Tracker`); every part is off (draws
nothing, changes nothing) when its keys are 0.

* :class:`SensorNoise` (``[noise]``): IR ranges get Gaussian noise of ``ir_sigma`` m and
  each reading is lost ("nothing seen", the sensor range) with probability
  ``ir_dropout``; each commanded wheel speed is multiplied by ``1 + N(0, wheel_sigma)``, and
  with probability ``wheel_slip`` a wheel slips for the tick (it turns without driving the
  robot: its speed over ground is 0).
"""

from __future__ import annotations

import numpy as np


class SensorNoise:
    """IR and wheel noise. ``section``: the validated ``[noise]`` section."""

    def __init__(self, section, rng: np.random.Generator):
        self.ir_sigma = float(section.ir_sigma)
        self.ir_dropout = float(section.ir_dropout)
        self.wheel_sigma = float(section.wheel_sigma)
        self.wheel_slip = float(section.wheel_slip)
        self.rng = rng

    def ir(self, ranges: np.ndarray, ir_range: float) -> np.ndarray:
        """(N, 8) IR ranges, m, as the robots read them (clipped to [0, ir_range])."""
        if self.ir_sigma == 0.0 and self.ir_dropout == 0.0:
            return ranges
        out = np.asarray(ranges, dtype=float).copy()
        seen = out < ir_range
        if self.ir_sigma > 0.0:
            noisy = out + self.rng.normal(0.0, self.ir_sigma, out.shape)
            out = np.where(seen, np.clip(noisy, 0.0, ir_range), out)
        if self.ir_dropout > 0.0:
            out[self.rng.random(out.shape) < self.ir_dropout] = ir_range
        return out

    def wheels(self, speeds: np.ndarray) -> np.ndarray:
        """(N, 2) wheel speeds, rad/s, as the wheels turn them over the ground."""
        if self.wheel_sigma == 0.0 and self.wheel_slip == 0.0:
            return speeds
        out = np.asarray(speeds, dtype=float).copy()
        if self.wheel_sigma > 0.0:
            out *= 1.0 + self.rng.normal(0.0, self.wheel_sigma, out.shape)
        if self.wheel_slip > 0.0:
            out[self.rng.random(out.shape) < self.wheel_slip] = 0.0
        return out
