"""``FinalPictureObserver``: ``final.png``, the last frame drawn like the 2D video.

Always attached. It asks for the last frame only (``last_frame_only``): the run hands it
that one frame after its last tick, so with rerun off and no video a run builds no frame
per tick and pays nothing per tick for observation.
"""

from __future__ import annotations

from pathlib import Path

from swarm_mj.observe.base import Frame, SceneInfo
from swarm_mj.observe.draw2d import TopDownCanvas


class FinalPictureObserver:
    """Writes the last recorded frame as a PNG when the run closes.

    Args:
        path: the .png to write (parent folders are made).
        size: (width, height) in pixels, rounded down to even numbers.
    """

    last_frame_only = True

    def __init__(self, path: str | Path, size: tuple[int, int] = (1000, 1000)):
        self.path = Path(path)
        self.size = size
        self._scene: SceneInfo | None = None
        self._last: Frame | None = None

    def start(self, scene: SceneInfo) -> None:
        self._scene = scene

    def record(self, frame: Frame) -> None:
        self._last = frame

    def close(self, summary: dict) -> None:
        if self._scene is None:
            return
        import imageio.v2 as imageio

        canvas = TopDownCanvas(self._scene, self.size)
        img = canvas.draw(self._last) if self._last is not None else canvas.draw_empty()
        self.path.parent.mkdir(parents=True, exist_ok=True)
        imageio.imwrite(self.path, img)
