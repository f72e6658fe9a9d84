"""``Video2DObserver``: an mp4 of the top-down drawing (:mod:`swarm_mj.observe.draw2d`)."""

from __future__ import annotations

from pathlib import Path

from swarm_mj.observe._video import FrameClock, open_mp4, write_frames
from swarm_mj.observe.base import Frame, SceneInfo
from swarm_mj.observe.draw2d import TopDownCanvas


class Video2DObserver:
    """Writes a top-down h264 mp4, one frame per ``1 / fps`` s of sim time.

    Args:
        path: the .mp4 to write (parent folders are made).
        fps: frames per second of sim time (the video plays in sim time).
        size: (width, height) in pixels, rounded down to even numbers.
    """

    def __init__(self, path: str | Path, fps: float = 10.0, size: tuple[int, int] = (720, 720)):
        self.path = Path(path)
        self.fps = float(fps)
        self.size = size
        self._clock = FrameClock(self.fps)
        self._canvas: TopDownCanvas | None = None
        self._writer = None
        self.frames_written = 0

    def start(self, scene: SceneInfo) -> None:
        self._canvas = TopDownCanvas(scene, self.size)
        self._writer = open_mp4(self.path, self.fps)

    def record(self, frame: Frame) -> None:
        due = self._clock.frames_due(frame.sim_time)
        if due:
            write_frames(self._writer, self._canvas.draw(frame), due)
            self.frames_written += due

    def close(self, summary: dict) -> None:
        if self._writer is not None:
            if self.frames_written == 0:  # an empty mp4 is not a valid file: show the arena
                self._writer.append_data(self._canvas.draw_empty())
                self.frames_written = 1
            self._writer.close()
            self._writer = None
