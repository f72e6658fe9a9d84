"""``FinalPictureObserver``: ``final.png``, the last frame drawn like the 2D video.

Always attached. ``record`` only keeps a reference to the frame (O(1), no copy, no
drawing): with rerun off and no video, a run pays nothing per tick for observation.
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
