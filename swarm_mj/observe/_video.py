"""What the two video sinks share: sub-sampling ticks to frames, and the mp4 writer."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np


def expected_frame_count(t_first: float, t_last: float, fps: float) -> int:
    """Frames a video sink writes for ticks from ``t_first`` to ``t_last`` (s of sim time).

    Frame k shows the first tick with ``sim_time - t_first >= k / fps``; when ticks are
    sparser than frames, a tick is repeated so the video plays in real (sim) time.
    """
    return int(math.floor((t_last - t_first) * fps + 1e-6)) + 1


class FrameClock:
    """Counts how many video frames each tick must be written for."""

    def __init__(self, fps: float):
        if not fps > 0:
            raise ValueError(f"fps {fps}: expected a number > 0")
        self.fps = float(fps)
        self.t_first: float | None = None
        self.written = 0

    def frames_due(self, sim_time: float) -> int:
        """How many frames to write now for a tick at ``sim_time`` (0 most ticks)."""
        if self.t_first is None:
            self.t_first = float(sim_time)
        due = expected_frame_count(self.t_first, float(sim_time), self.fps) - self.written
        due = max(due, 0)
        self.written += due
        return due


def open_mp4(path: str | Path, fps: float):
    """An imageio writer for h264 / yuv420p mp4 (the ffmpeg bundled by imageio-ffmpeg).

    Frames must have even dimensions; ``macro_block_size=1`` stops imageio from resizing.
    """
    import imageio.v2 as imageio

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    return imageio.get_writer(
        str(path),
        format="FFMPEG",
        mode="I",
        fps=float(fps),
        codec="libx264",
        pixelformat="yuv420p",
        macro_block_size=1,
        quality=8,
        ffmpeg_log_level="error",
    )


def write_frames(writer, img: np.ndarray, count: int) -> None:
    for _ in range(count):
        writer.append_data(img)
