"""A top-down drawing of one frame, in numpy (the paper's Fig. 4, top row): the 2D video.

:class:`TopDownCanvas` splits an image of the requested size (even dimensions, for
h264/yuv420p) into the map and a panel (on the right of a landscape image, below a square
or portrait one). The map shows the view box (the flock's bounding box, or the whole arena)
and draws, back to front: obstacles, arena walls, connections (thin grey), robots (discs
in state colours, dark outline), heading lines, links (thick, one colour per port type),
then a scale bar in metres. The panel holds the title (experiment, seed, fidelity), the
simulated time and the legend (:mod:`swarm_mj.observe.legend`). Every primitive is drawn
for the whole swarm in one vectorised call, anti-aliased (each pixel mixed by its exact
coverage); text is FreeType's (:mod:`.text`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from swarm_mj.observe import colors, move_layer
from swarm_mj.observe import framing as framing_mod
from swarm_mj.observe.base import Frame, SceneInfo
from swarm_mj.observe.framing import FRAMINGS
from swarm_mj.observe.legend import LegendEntry, legend_entries
from swarm_mj.observe.text import TextPainter


def even_size(size: tuple[int, int]) -> tuple[int, int]:
    """(width, height) rounded down to even numbers, at least 2 x 2."""
    w, h = (int(v) for v in size)
    if w < 2 or h < 2:
        raise ValueError(f"image size {size}: expected at least 2 x 2 pixels")
    return w - w % 2, h - h % 2


@lru_cache(maxsize=64)
def _disc_offsets(radius_px: float) -> np.ndarray:
    """(K, 2) int (drow, dcol) offsets of the pixels within ``radius_px`` + 1.5 of a centre
    (the disc and the ring its anti-aliased edge may touch)."""
    r = max(float(radius_px), 0.5) + 1.5
    n = int(np.ceil(r))
    d = np.arange(-n, n + 1)
    dr, dc = np.meshgrid(d, d, indexing="ij")
    keep = dr**2 + dc**2 <= r * r + 1e-9
    off = np.stack([dr[keep], dc[keep]], axis=1)
    off.setflags(write=False)
    return off


def _blend(img: np.ndarray, rows: np.ndarray, cols: np.ndarray, cover: np.ndarray,
           rgb: np.ndarray) -> None:
    """Mix ``rgb`` ((3,) or one row per pixel) into pixels (rows, cols) by ``cover`` in
    [0, 1]; pixels outside the image or with no coverage are skipped. A pixel listed twice
    gets one of its entries (the drawing functions give both the same coverage)."""
    h, w = img.shape[:2]
    ok = (rows >= 0) & (rows < h) & (cols >= 0) & (cols < w) & (cover > 0.0)
    flat = img.reshape(-1, 3)  # a view: flat indices are cheaper than (row, col) pairs
    idx = rows[ok] * w + cols[ok]
    a = cover[ok]
    rgb = np.asarray(rgb, dtype=np.uint8)
    if rgb.ndim == 2:
        rgb = rgb[ok]
    full = a >= 1.0  # the inside: copied, no arithmetic
    flat[idx[full]] = rgb[full] if rgb.ndim == 2 else rgb
    part = ~full
    idx, a = idx[part], a[part, None].astype(np.float32)
    colour = (rgb[part] if rgb.ndim == 2 else rgb).astype(np.float32)
    old = flat[idx].astype(np.float32)
    flat[idx] = (old + a * (colour - old) + 0.5).astype(np.uint8)


_SUBPIXEL = 4  # disc centres are placed to 1/4 px: coverage tables per fraction


@lru_cache(maxsize=64)
def _disc_cover_table(radius_px: float) -> np.ndarray:
    """(SUBPIXEL^2, K) float32 coverage of the offsets ``_disc_offsets(radius_px)`` for a
    centre at each quarter-pixel fraction (fy, fx) in [-0.5, 0.5): the disc's pixels are
    looked up instead of computing a distance per pixel per frame."""
    off = _disc_offsets(radius_px).astype(np.float64)
    frac = (np.arange(_SUBPIXEL) + 0.5) / _SUBPIXEL - 0.5
    fy, fx = np.meshgrid(frac, frac, indexing="ij")
    dist = np.hypot(off[None, :, 0] - fy.reshape(-1, 1), off[None, :, 1] - fx.reshape(-1, 1))
    table = np.clip(max(float(radius_px), 0.5) + 0.5 - dist, 0.0, 1.0).astype(np.float32)
    table.setflags(write=False)
    return table


def draw_discs(img: np.ndarray, centers: np.ndarray, radius_px: float, rgb: np.ndarray) -> None:
    """Filled anti-aliased discs at (M, 2) pixel centres (col, row); ``rgb`` (3,) or (M, 3).

    Coverage of a pixel = clip(radius + 0.5 - distance of its centre, 0, 1), the centre
    rounded to a quarter pixel (coverage tables, :func:`_disc_cover_table`)."""
    if len(centers) == 0:
        return
    centers = np.asarray(centers, dtype=np.float64).reshape(-1, 2)
    radius_px = round(float(radius_px), 2)
    off = _disc_offsets(radius_px)
    c = np.rint(centers).astype(np.int64)
    q = np.clip(np.floor((centers - c + 0.5) * _SUBPIXEL).astype(np.int64), 0, _SUBPIXEL - 1)
    cover = _disc_cover_table(radius_px)[q[:, 1] * _SUBPIXEL + q[:, 0]].ravel()
    rows = (c[:, 1:2] + off[None, :, 0]).ravel()
    cols = (c[:, 0:1] + off[None, :, 1]).ravel()
    rgb = np.asarray(rgb, dtype=np.uint8)
    if rgb.ndim == 2:
        rgb = np.repeat(rgb, len(off), axis=0)
    _blend(img, rows, cols, cover, rgb)


def draw_segments(
    img: np.ndarray, p0: np.ndarray, p1: np.ndarray, width_px: float, rgb: np.ndarray
) -> None:
    """Anti-aliased line segments (round caps) between (M, 2) pixel points (col, row);
    ``rgb`` (3,) or (M, 3). Coverage of a pixel = clip(width / 2 + 0.5 - its distance to the
    segment, 0, 1), so the pixels one segment touches twice get one value."""
    if len(p0) == 0:
        return
    p0 = np.asarray(p0, dtype=np.float64).reshape(-1, 2)
    p1 = np.asarray(p1, dtype=np.float64).reshape(-1, 2)
    half = max(float(width_px), 1.0) / 2.0
    if half <= 1.0:
        _thin_segments(img, p0, p1, half, rgb)
        return
    d = p1 - p0
    length = np.linalg.norm(d, axis=1)
    # samples 2 (half + 1) apart, each with a stamp of radius sqrt(2) (half + 1): the stamps
    # cover the band out to half + 1 px, where the coverage reaches 0
    reach = half + 1.0
    step = 2.0 * reach
    n = np.ceil(length / step).astype(np.int64) + 1
    seg = np.repeat(np.arange(len(p0)), n)
    start = np.cumsum(n) - n
    k = np.arange(seg.size) - start[seg]
    t = (k / np.maximum(n[seg] - 1, 1))[:, None]
    pts = np.rint(p0[seg] + t * d[seg]).astype(np.int64)
    off = _disc_offsets(np.sqrt(2.0) * reach - 1.5 + 0.5)
    rows = (pts[:, 1:2] + off[None, :, 0]).ravel()
    cols = (pts[:, 0:1] + off[None, :, 1]).ravel()
    sid = np.repeat(seg, len(off))
    # exact distance from each pixel centre to its segment (float32: half the memory traffic)
    p0f, df = p0.astype(np.float32), d.astype(np.float32)
    qx = cols.astype(np.float32) - p0f[sid, 0]
    qy = rows.astype(np.float32) - p0f[sid, 1]
    dx, dy = df[sid, 0], df[sid, 1]
    inv = (1.0 / np.maximum(df[:, 0] ** 2 + df[:, 1] ** 2, 1e-12))[sid]
    t = np.clip((qx * dx + qy * dy) * inv, 0.0, 1.0)
    qx -= t * dx
    qy -= t * dy
    cover = np.clip(np.float32(half + 0.5) - np.sqrt(qx * qx + qy * qy), 0.0, 1.0)
    rgb = np.asarray(rgb, dtype=np.uint8)
    if rgb.ndim == 2:
        rgb = rgb[sid]
    _blend(img, rows, cols, cover, rgb)


def _thin_segments(img: np.ndarray, p0: np.ndarray, p1: np.ndarray, half: float,
                   rgb: np.ndarray) -> None:
    """Segments at most 2 px wide: one sample per pixel along the major axis, and across it
    only the pixels the line can cover (2 * ceil(half + 0.5) + 1), each by its distance to
    the line (a Wu-style line; 2 to 3 times fewer pixels than round stamps)."""
    d = p1 - p0
    steep = np.abs(d[:, 1]) > np.abs(d[:, 0])  # major axis: rows (y) for steep segments
    major = np.where(steep, np.abs(d[:, 1]), np.abs(d[:, 0]))
    n = np.ceil(major).astype(np.int64) + 1
    seg = np.repeat(np.arange(len(p0)), n)
    start = np.cumsum(n) - n
    k = np.arange(seg.size) - start[seg]
    t = (k / np.maximum(n[seg] - 1, 1)).astype(np.float32)
    pts = p0[seg].astype(np.float32) + t[:, None] * d[seg].astype(np.float32)
    m = int(np.ceil(half + 0.5))
    off = np.arange(-m, m + 1, dtype=np.float32)
    st = steep[seg]
    along = np.where(st, pts[:, 1], pts[:, 0])
    across = np.where(st, pts[:, 0], pts[:, 1])
    base = np.rint(along)
    cross = np.rint(across)[:, None] + off[None, :]
    # distance to the line measured across, times cos of the line's angle to the major axis
    length = np.hypot(d[:, 0], d[:, 1]).astype(np.float32)
    cos = (major.astype(np.float32) / np.maximum(length, 1e-6))[seg]
    dist = np.abs(cross - across[:, None]) * cos[:, None]
    cover = np.clip(np.float32(half + 0.5) - dist, 0.0, 1.0).ravel()
    base = np.repeat(base, len(off))
    cross = cross.ravel()
    stw = np.repeat(st, len(off))
    rows = np.where(stw, base, cross).astype(np.int64)
    cols = np.where(stw, cross, base).astype(np.int64)
    rgb = np.asarray(rgb, dtype=np.uint8)
    if rgb.ndim == 2:
        rgb = np.repeat(rgb[seg], len(off), axis=0)
    _blend(img, rows, cols, cover, rgb)


def fill_rect(img: np.ndarray, x0: float, y0: float, x1: float, y1: float, rgb) -> None:
    """Fill columns [x0, x1) and rows [y0, y1) (pixels, clipped) with ``rgb``."""
    h, w = img.shape[:2]
    c0, c1 = max(int(round(x0)), 0), min(int(round(x1)), w)
    r0, r1 = max(int(round(y0)), 0), min(int(round(y1)), h)
    if c0 < c1 and r0 < r1:
        img[r0:r1, c0:c1] = rgb


@dataclass(frozen=True)
class Overlay:
    """Which annotations a picture carries (the layout is the same either way).

    Attributes:
        title: experiment, seed and fidelity (``SceneInfo.title``).
        clock: the simulated time, ``t = 12.3 s``.
        legend: robot states and link types.
        scale_bar: a bar of a round length in metres, bottom left of the map.
    """

    title: bool = True
    clock: bool = True
    legend: bool = True
    scale_bar: bool = True


#: Images smaller than this (px, either side) get no panel: the map alone.
MIN_OVERLAY_PX = 240
#: Everything on (the default of every picture and video).
FULL_OVERLAY = Overlay()
TEXT_RGB = np.array((30, 30, 30), dtype=np.uint8)
PANEL_RGB = np.array((255, 255, 255), dtype=np.uint8)
RULE_RGB = np.array((200, 200, 200), dtype=np.uint8)


class TopDownCanvas:
    """Draws frames of one scene into (H, W, 3) uint8 images.

    Args:
        scene: the run's scene (arena size, obstacles, robot radius, port names, title).
        size: (width, height) in pixels; rounded down to even numbers.
        margin: blank border around the arena walls (arena framing), in robot radii.
        draw_connections: draw the neighbourhood graph (thin grey).
        framing: "flock" (the view follows the flock's bounding box) or "arena" (the
            whole arena, fixed).
        overlay: an :class:`Overlay` (default: everything), or None for the map alone over
            the whole image (no panel; also below MIN_OVERLAY_PX pixels).
        follow: with "flock" framing, glide the view from frame to frame
            (:class:`~swarm_mj.observe.framing.ViewFollower`, for videos) instead of
            jumping to each frame's box.
    """

    def __init__(
        self,
        scene: SceneInfo,
        size: tuple[int, int] = (800, 800),
        margin: float = 2.0,
        draw_connections: bool = True,
        *,
        framing: str = "flock",
        overlay: Overlay | None = FULL_OVERLAY,
        follow: bool = False,
    ):
        if framing not in FRAMINGS:
            raise ValueError(f"framing {framing!r}: expected one of {', '.join(FRAMINGS)}")
        self.scene = scene
        self.width, self.height = even_size(size)
        self.framing = framing
        self.overlay = overlay if min(self.width, self.height) >= MIN_OVERLAY_PX else None
        self.draw_connections = draw_connections
        self._follower = framing_mod.ViewFollower() if follow else None
        self._arena_box = framing_mod.arena_box(scene.arena_size, scene.robot_radius, margin)
        self.entries: list[LegendEntry] = legend_entries(scene.port_names, draw_connections)
        self.entries += move_layer.role_entries(scene.role_names)
        self._layout()
        self.box = framing_mod.fit_aspect(self._arena_box, self.map_w / self.map_h)
        self._set_view(self.box)
        self._static_bg = self._draw_background() if framing == "arena" else None
        self._panel = self._draw_panel()

    # ----------------------------------------------------------------- layout
    def _layout(self) -> None:
        w, h = self.width, self.height
        base = max(10.0, round(min(w, h) / 40.0))
        self.font = TextPainter(base)
        self.font_bold = TextPainter(1.1 * base, bold=True)
        self.font_clock = TextPainter(1.25 * base)
        self.pad = int(round(0.8 * base))
        if self.overlay is None:
            self.map_x, self.map_y, self.map_w, self.map_h = 0, 0, w, h
            self.panel = None
            return
        if w >= 1.2 * h:  # landscape: a panel on the right
            pw = max(int(round(0.24 * w)), min(160, w // 3))
            pw -= pw % 2
            self.side = "right"
            self.map_x, self.map_y, self.map_w, self.map_h = 0, 0, w - pw, h
            self.panel = (w - pw, 0, pw, h)
        else:  # a band below the map: title and clock, then the legend in rows
            self.side = "bottom"
            rows = self._legend_rows(w - 2 * self.pad)
            ph = 2 * self.pad + self.font_clock.line_height + rows * self.font.line_height
            ph = min(ph + ph % 2, h // 2)
            self.map_x, self.map_y, self.map_w, self.map_h = 0, 0, w, h - ph
            self.panel = (0, h - ph, w, ph)

    def _swatch_w(self) -> int:
        return int(round(2.2 * self.font.size_px))

    def _entry_w(self, e: LegendEntry) -> int:
        return self._swatch_w() + int(0.4 * self.font.size_px) + self.font.width(e.label)

    def _legend_rows(self, width: int) -> int:
        rows, x = 1, 0
        gap = int(1.2 * self.font.size_px)
        for e in self.entries:
            ew = self._entry_w(e)
            if x and x + ew > width:
                rows, x = rows + 1, 0
            x += ew + gap
        return rows

    # ------------------------------------------------------------------- view
    def _set_view(self, box: np.ndarray) -> None:
        self.box = np.asarray(box, dtype=np.float64)
        self.scale = self.map_w / (self.box[1] - self.box[0])  # px per m (output image)
        self.robot_px = max(self.scene.robot_radius * self.scale, 1.0)

    def view_for(self, frame: Frame | None) -> np.ndarray:
        """(4,) the view box (m) the next drawing of ``frame`` uses."""
        aspect = self.map_w / self.map_h
        if self.framing == "arena" or frame is None or len(frame.poses) == 0:
            return framing_mod.fit_aspect(self._arena_box, aspect)
        poses = np.asarray(frame.poses, dtype=np.float64).reshape(-1, 3)
        target = framing_mod.fit_aspect(
            framing_mod.flock_box(poses[:, :2], self.scene.robot_radius), aspect
        )
        if self._follower is not None:
            return framing_mod.fit_aspect(self._follower.update(target), aspect)
        return target

    def to_px(self, xy: np.ndarray) -> np.ndarray:
        """(M, 2) world points (m) -> (M, 2) pixel coordinates (col, row) in the output
        image, y up, for the current view box."""
        return self._to_buf(xy) + np.array([self.map_x, self.map_y])

    def _to_buf(self, xy: np.ndarray) -> np.ndarray:
        xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
        s = self.scale
        out = np.empty_like(xy)
        out[:, 0] = (xy[:, 0] - self.box[0]) * s
        out[:, 1] = (self.box[3] - xy[:, 1]) * s
        return out

    # ---------------------------------------------------------------- drawing
    def _draw_background(self) -> np.ndarray:
        img = np.empty((self.map_h, self.map_w, 3), dtype=np.uint8)
        bg = colors.BACKGROUND_RGB
        if bg[0] == bg[1] == bg[2]:
            img.fill(int(bg[0]))  # 20 times faster than broadcasting an RGB triple
        else:
            img[:] = bg
        for ob in self.scene.obstacles:
            pos = np.asarray(ob["pos"], dtype=np.float64)[:2]
            if ob.get("kind") == "box":
                hx, hy = np.broadcast_to(np.asarray(ob["size"], dtype=np.float64), (2,))[:2]
                (c0, r0), (c1, r1) = self._to_buf(
                    [[pos[0] - hx, pos[1] + hy], [pos[0] + hx, pos[1] - hy]]
                )
                fill_rect(img, c0, r0, c1, r1, colors.OBSTACLE_RGB)
            else:
                radius = float(np.ravel(ob["size"])[0])
                draw_discs(img, self._to_buf(pos), radius * self.scale, colors.OBSTACLE_RGB)
        aw, ah = (float(v) / 2.0 for v in self.scene.arena_size)
        corners = np.array([[-aw, -ah], [aw, -ah], [aw, ah], [-aw, ah]])
        (c0, r0), (c1, r1) = self._to_buf(corners[[0, 2]])  # bottom left, top right
        wall = 2.0  # px, centred on the wall line
        for x0, y0, x1, y1 in ((c0, r1, c1, r1), (c0, r0, c1, r0), (c0, r1, c0, r0),
                               (c1, r1, c1, r0)):
            fill_rect(img, x0 - wall / 2, y0 - wall / 2, x1 + wall / 2, y1 + wall / 2,
                      colors.WALL_RGB)
        img.setflags(write=False)
        return img

    def _draw_map(self, frame: Frame | None) -> np.ndarray:
        box = self.view_for(frame)
        if self._static_bg is None or not np.array_equal(box, self.box):
            self._set_view(box)
            if self.framing == "arena":
                self._static_bg = self._draw_background()
        bg = self._static_bg if self._static_bg is not None else self._draw_background()
        img = bg.copy()
        if frame is None or len(frame.poses) == 0:
            return img
        poses = np.asarray(frame.poses, dtype=np.float64).reshape(-1, 3)
        centers = self._to_buf(poses[:, :2])
        r = self.robot_px
        thin = 1.0 if r < 6 else 1.5
        if self.draw_connections and len(frame.connections):
            e = np.asarray(frame.connections, dtype=np.int64).reshape(-1, 2)
            draw_segments(img, centers[e[:, 0]], centers[e[:, 1]], thin, colors.CONNECTION_RGB)
        move_layer.draw_top_down(self, img, frame, "under")  # goal zones, objects
        if self.robot_px >= 2.5:
            draw_discs(img, centers, r, colors.OUTLINE_RGB)
            draw_discs(img, centers, r - 1.0, colors.state_rgb(frame.robot_state))
        else:
            draw_discs(img, centers, r, colors.state_rgb(frame.robot_state))
        if self.robot_px >= 3.0:
            tip = poses[:, :2] + self.scene.robot_radius * np.stack(
                [np.cos(poses[:, 2]), np.sin(poses[:, 2])], axis=1
            )
            draw_segments(img, centers, self._to_buf(tip), 1.0, colors.HEADING_RGB)
        if len(frame.links):
            links = np.asarray(frame.links, dtype=np.int64).reshape(-1, 3)
            rgb = colors.PORT_RGB[links[:, 2] % len(colors.PORT_RGB)]
            width = max(2.0, 0.45 * r)
            draw_segments(img, centers[links[:, 0]], centers[links[:, 1]], width, rgb)
        move_layer.draw_top_down(self, img, frame, "over")  # role marks
        return img

    def _draw_scale_bar(self, img: np.ndarray) -> None:
        """A bar of a round length (about a fifth of the map) with its length in metres."""
        length = framing_mod.nice_length(0.22 * self.map_w / self.scale)
        bar = length * self.scale
        f = self.font
        label = framing_mod.length_label(length)
        x0 = self.map_x + self.pad
        y1 = self.map_y + self.map_h - self.pad
        bar_h = max(3, int(round(0.3 * f.size_px)))
        box_w = max(bar, f.width(label)) + 2 * int(0.5 * f.size_px)
        box_h = f.line_height + bar_h + int(0.9 * f.size_px)
        fill_rect(img, x0, y1 - box_h, x0 + box_w, y1, PANEL_RGB)
        bx = x0 + int(0.5 * f.size_px)
        by = y1 - int(0.4 * f.size_px) - bar_h
        fill_rect(img, bx, by, bx + bar, by + bar_h, TEXT_RGB)
        f.draw(img, label, bx, by - int(0.35 * f.size_px), TEXT_RGB)

    def _draw_panel(self) -> np.ndarray | None:
        """The panel's static part (title, legend); the clock is added per frame."""
        if self.panel is None:
            return None
        px, py, pw, ph = self.panel
        img = np.empty((ph, pw, 3), dtype=np.uint8)
        img[:] = PANEL_RGB
        places = self._panel_places()
        ov = self.overlay
        sw = self._swatch_w()
        for e, (x, baseline) in places["legend"] if ov.legend else []:
            cy = baseline - 0.35 * self.font.size_px
            if e.kind in ("state", "role"):
                c = np.array([[x + sw / 2.0, cy]])
                rad = 0.45 * self.font.size_px
                draw_discs(img, c, rad, colors.OUTLINE_RGB)
                draw_discs(img, c, rad - 1.0, np.asarray(e.rgb, dtype=np.uint8))
            else:
                w = 0.3 * self.font.size_px if e.kind == "link" else 1.0
                p0, p1 = np.array([[x, cy]]), np.array([[x + sw, cy]])
                draw_segments(img, p0, p1, max(w, 1.0), np.asarray(e.rgb, dtype=np.uint8))
        if self.side == "right":
            fill_rect(img, 0, 0, 1, ph, RULE_RGB)
        else:
            fill_rect(img, 0, 0, pw, 1, RULE_RGB)
        if ov.title:
            for (text, bold), (x, baseline) in places["title"]:
                (self.font_bold if bold else self.font).draw(img, text, x, baseline, TEXT_RGB)
        if ov.legend:
            for text, (x, baseline) in places["headings"]:
                self.font.draw(img, text, x, baseline, np.array((90, 90, 90)))
            for e, (x, baseline) in places["legend"]:
                self.font.draw(img, e.label, x + sw + 0.4 * self.font.size_px, baseline, TEXT_RGB)
        img.setflags(write=False)
        return img

    def _panel_places(self) -> dict:
        """Where the panel's pieces go, in panel pixels: title lines, the clock's
        baseline, legend entries (x, baseline)."""
        px, py, pw, ph = self.panel
        pad, f = self.pad, self.font
        experiment = self.scene.experiment or ""
        rest = self.scene.title[len(experiment):].strip() if experiment else self.scene.title
        places: dict = {"title": [], "headings": [], "legend": []}
        if self.side == "right":
            y = pad
            if experiment:
                y += self.font_bold.line_height
                places["title"].append(((experiment, True), (pad, y - 0.25 * f.size_px)))
            if rest:
                y += f.line_height
                places["title"].append(((rest.lstrip("· ").strip(), False),
                                        (pad, y - 0.25 * f.size_px)))
            y += self.font_clock.line_height + pad // 2
            places["clock"] = (pad, y - 0.25 * f.size_px)
            y += pad
            groups = [("robots", [e for e in self.entries if e.kind == "state"]),
                      ("links", [e for e in self.entries if e.kind in ("link", "connection")]),
                      ("roles", [e for e in self.entries if e.kind == "role"])]
            groups = [g for g in groups if g[1]]
            for heading, entries in groups:
                y += f.line_height
                places["headings"].append((heading, (pad, y - 0.25 * f.size_px)))
                for e in entries:
                    y += f.line_height
                    places["legend"].append((e, (pad, y - 0.25 * f.size_px)))
                y += pad // 2
        else:
            y = pad + self.font_clock.line_height
            places["title"].append(((self.scene.title, True), (pad, y - 0.3 * f.size_px)))
            clock_w = self.font_clock.width("t = 0000.0 s")
            places["clock"] = (pw - pad - clock_w, y - 0.3 * f.size_px)
            x, gap = pad, int(1.2 * f.size_px)
            y += f.line_height
            for e in self.entries:
                ew = self._entry_w(e)
                if x > pad and x + ew > pw - pad:
                    x, y = pad, y + f.line_height
                places["legend"].append((e, (x, y - 0.3 * f.size_px)))
                x += ew + gap
        return places

    def _compose(self, frame: Frame | None) -> np.ndarray:
        out = np.empty((self.height, self.width, 3), dtype=np.uint8)
        out[self.map_y : self.map_y + self.map_h, self.map_x : self.map_x + self.map_w] = (
            self._draw_map(frame)
        )
        if self.panel is None:
            return out
        if self.overlay.scale_bar:
            self._draw_scale_bar(out)
        px, py, pw, ph = self.panel
        out[py : py + ph, px : px + pw] = self._panel
        if self.overlay.clock and frame is not None:
            x, baseline = self._clock_place
            self.font_clock.draw(out, f"t = {frame.sim_time:.1f} s", px + x, py + baseline,
                                 TEXT_RGB)
        return out

    @property
    def _clock_place(self) -> tuple[float, float]:
        if not hasattr(self, "_clock_xy"):
            self._clock_xy = self._panel_places()["clock"]
        return self._clock_xy

    def map_pixels(self, img: np.ndarray) -> np.ndarray:
        """The map part of an image this canvas drew (a view, without the panel)."""
        return img[self.map_y : self.map_y + self.map_h, self.map_x : self.map_x + self.map_w]

    def panel_pixels(self, img: np.ndarray) -> np.ndarray | None:
        """The panel part of an image this canvas drew (a view), or None without panel."""
        if self.panel is None:
            return None
        x, y, w, h = self.panel
        return img[y : y + h, x : x + w]

    def draw_empty(self) -> np.ndarray:
        """A new image of the arena alone."""
        return self._compose(None)

    def draw(self, frame: Frame) -> np.ndarray:
        """A new (H, W, 3) uint8 image of ``frame``."""
        return self._compose(frame)
