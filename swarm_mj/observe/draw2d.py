"""A top-down drawing of one frame, in numpy (the paper's Fig. 4, top row): the 2D video.

:class:`TopDownCanvas` splits an image of the requested size (even dimensions, for
h264/yuv420p) into the map and a panel (on the right of a landscape image, below a square
or portrait one). The map shows the view box (the flock's bounding box, or the whole arena)
and draws, back to front: obstacles, arena walls, connections (thin grey), robots (discs
in state colours, dark outline), heading lines, links (thick, one colour per port type),
then a scale bar in metres. The panel holds the title (experiment, seed, fidelity), the
simulated time and the legend (:mod:`swarm_mj.observe.legend`). Every primitive is drawn
for the whole swarm in one vectorised call, anti-aliased (each pixel mixed by its exact
coverage: the primitives of :mod:`.raster`); text is FreeType's (:mod:`.text`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

import swarm_mj.observe.colors as colors
import swarm_mj.observe.framing as framing_mod
import swarm_mj.observe.move_layer as move_layer
from swarm_mj.observe.base import Frame, SceneInfo
from swarm_mj.observe.framing import FRAMINGS
from swarm_mj.observe.legend import LegendEntry, legend_entries
from swarm_mj.observe.raster import draw_discs, draw_segments, even_size, fill_rect
from swarm_mj.observe.text import TextPainter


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
