"""A top-down drawing of one frame, in pure numpy (the paper's Fig. 4, top row).

:class:`TopDownCanvas` fits the arena into an image of the requested size (even
dimensions, for h264/yuv420p) and draws, back to front: arena walls and obstacles (drawn
once, at construction), connections (thin grey), robots (discs in state colours, dark
outline), heading lines, links (thick, one colour per port type). Every primitive is drawn
for the whole swarm in one vectorised call, so 1000 robots cost a few milliseconds.

No anti-aliasing and no text (no font dependency); the legend is in docs/observe.md.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from swarm_mj.observe import colors
from swarm_mj.observe.base import Frame, SceneInfo


def even_size(size: tuple[int, int]) -> tuple[int, int]:
    """(width, height) rounded down to even numbers, at least 2 x 2."""
    w, h = (int(v) for v in size)
    if w < 2 or h < 2:
        raise ValueError(f"image size {size}: expected at least 2 x 2 pixels")
    return w - w % 2, h - h % 2


@lru_cache(maxsize=64)
def _disc_offsets(radius_px: float) -> np.ndarray:
    """(K, 2) int (drow, dcol) offsets of the pixels within ``radius_px`` of a centre."""
    r = max(float(radius_px), 0.5)
    n = int(np.ceil(r))
    d = np.arange(-n, n + 1)
    dr, dc = np.meshgrid(d, d, indexing="ij")
    keep = dr**2 + dc**2 <= r * r + 1e-9
    off = np.stack([dr[keep], dc[keep]], axis=1)
    off.setflags(write=False)
    return off


def _stamp(img: np.ndarray, rows: np.ndarray, cols: np.ndarray, rgb: np.ndarray) -> None:
    """Set pixels (rows, cols) to ``rgb`` ((3,) or one row per pixel), clipped to the image."""
    h, w = img.shape[:2]
    ok = (rows >= 0) & (rows < h) & (cols >= 0) & (cols < w)
    if rgb.ndim == 2:
        rgb = rgb[ok]
    img[rows[ok], cols[ok]] = rgb


def draw_discs(img: np.ndarray, centers: np.ndarray, radius_px: float, rgb: np.ndarray) -> None:
    """Filled discs at (M, 2) pixel centres (col, row); ``rgb`` (3,) or (M, 3)."""
    if len(centers) == 0:
        return
    off = _disc_offsets(radius_px)
    c = np.rint(centers).astype(np.int64)
    rows = (c[:, 1:2] + off[None, :, 0]).ravel()
    cols = (c[:, 0:1] + off[None, :, 1]).ravel()
    rgb = np.asarray(rgb, dtype=np.uint8)
    if rgb.ndim == 2:
        rgb = np.repeat(rgb, len(off), axis=0)
    _stamp(img, rows, cols, rgb)


def draw_segments(
    img: np.ndarray, p0: np.ndarray, p1: np.ndarray, width_px: float, rgb: np.ndarray
) -> None:
    """Line segments between (M, 2) pixel points (col, row); ``rgb`` (3,) or (M, 3)."""
    if len(p0) == 0:
        return
    p0 = np.asarray(p0, dtype=np.float64)
    p1 = np.asarray(p1, dtype=np.float64)
    length = np.linalg.norm(p1 - p0, axis=1)
    n = np.ceil(length).astype(np.int64) + 1  # samples per segment, one per pixel of length
    seg = np.repeat(np.arange(len(p0)), n)
    start = np.cumsum(n) - n
    k = np.arange(seg.size) - start[seg]
    t = (k / np.maximum(n[seg] - 1, 1))[:, None]
    pts = p0[seg] + t * (p1[seg] - p0[seg])
    rgb = np.asarray(rgb, dtype=np.uint8)
    if rgb.ndim == 2:
        rgb = rgb[seg]
    if width_px <= 1.0:
        c = np.rint(pts).astype(np.int64)
        _stamp(img, c[:, 1], c[:, 0], rgb)
    else:
        draw_discs(img, pts, width_px / 2.0, rgb)


class TopDownCanvas:
    """Draws frames of one scene into (H, W, 3) uint8 images.

    Args:
        scene: the run's scene (arena size, obstacles, robot radius, port names).
        size: (width, height) in pixels; rounded down to even numbers.
        margin: blank border around the arena walls, in robot radii.
        draw_connections: draw the neighbourhood graph (thin grey).
    """

    def __init__(
        self,
        scene: SceneInfo,
        size: tuple[int, int] = (800, 800),
        margin: float = 2.0,
        draw_connections: bool = True,
    ):
        self.scene = scene
        self.width, self.height = even_size(size)
        aw, ah = (float(v) for v in scene.arena_size)
        pad = 2.0 * margin * scene.robot_radius
        self.scale = min(self.width / (aw + pad), self.height / (ah + pad))  # px per m
        self.draw_connections = draw_connections
        self.robot_px = max(scene.robot_radius * self.scale, 1.0)
        self._background = self._draw_arena()

    def to_px(self, xy: np.ndarray) -> np.ndarray:
        """(M, 2) world points (m) -> (M, 2) pixel coordinates (col, row), y up."""
        xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
        out = np.empty_like(xy)
        out[:, 0] = self.width / 2.0 + xy[:, 0] * self.scale
        out[:, 1] = self.height / 2.0 - xy[:, 1] * self.scale
        return out

    def _draw_arena(self) -> np.ndarray:
        img = np.empty((self.height, self.width, 3), dtype=np.uint8)
        img[:] = colors.BACKGROUND_RGB
        for ob in self.scene.obstacles:
            pos = np.asarray(ob["pos"], dtype=np.float64)[:2]
            if ob.get("kind") == "box":
                hx, hy = np.broadcast_to(np.asarray(ob["size"], dtype=np.float64), (2,))[:2]
                (c0, r0), (c1, r1) = self.to_px(
                    [[pos[0] - hx, pos[1] + hy], [pos[0] + hx, pos[1] - hy]]
                )
                r0, r1 = max(int(round(r0)), 0), min(int(round(r1)) + 1, self.height)
                c0, c1 = max(int(round(c0)), 0), min(int(round(c1)) + 1, self.width)
                img[r0:r1, c0:c1] = colors.OBSTACLE_RGB
            else:
                radius = float(np.ravel(ob["size"])[0])
                draw_discs(img, self.to_px(pos), radius * self.scale, colors.OBSTACLE_RGB)
        aw, ah = (float(v) / 2.0 for v in self.scene.arena_size)
        corners = np.array([[-aw, -ah], [aw, -ah], [aw, ah], [-aw, ah]])
        px = self.to_px(corners)
        draw_segments(img, px, np.roll(px, -1, axis=0), 2.0, colors.WALL_RGB)
        img.setflags(write=False)
        return img

    def draw_empty(self) -> np.ndarray:
        """A new image of the arena alone."""
        return self._background.copy()

    def draw(self, frame: Frame) -> np.ndarray:
        """A new (H, W, 3) uint8 image of ``frame``."""
        img = self._background.copy()
        poses = np.asarray(frame.poses, dtype=np.float64).reshape(-1, 3)
        if len(poses) == 0:
            return img
        centers = self.to_px(poses[:, :2])
        r = self.robot_px
        thin = 1.0 if r < 6 else 1.5
        if self.draw_connections and len(frame.connections):
            e = np.asarray(frame.connections, dtype=np.int64).reshape(-1, 2)
            draw_segments(img, centers[e[:, 0]], centers[e[:, 1]], thin, colors.CONNECTION_RGB)
        if r >= 2.5:
            draw_discs(img, centers, r, colors.OUTLINE_RGB)
            draw_discs(img, centers, r - 1.0, colors.state_rgb(frame.robot_state))
        else:
            draw_discs(img, centers, r, colors.state_rgb(frame.robot_state))
        if r >= 3.0:
            tip = poses[:, :2] + self.scene.robot_radius * np.stack(
                [np.cos(poses[:, 2]), np.sin(poses[:, 2])], axis=1
            )
            draw_segments(img, centers, self.to_px(tip), 1.0, colors.HEADING_RGB)
        if len(frame.links):
            links = np.asarray(frame.links, dtype=np.int64).reshape(-1, 3)
            rgb = colors.PORT_RGB[links[:, 2] % len(colors.PORT_RGB)]
            width = max(2.0, 0.45 * r)
            draw_segments(img, centers[links[:, 0]], centers[links[:, 1]], width, rgb)
        return img
