"""``FinalPictureObserver``: ``final.png``, the last frame drawn by matplotlib (Agg).

Always attached. It asks for the last frame only (``last_frame_only``): the run hands it
that one frame after its last tick, so with rerun off and no video a run builds no frame
per tick and pays nothing per tick for observation; the drawing happens once, at close.

The picture: the map (view box following the flock, or the whole arena) with a scale bar in
metres, and a panel with the title (experiment, seed, fidelity), the simulated time and the
legend (robot states from the state-code table, link types from the port names), in the
project's plot style (:mod:`swarm_mj.observe.style`). Same layout and colours as the 2D
video (:mod:`swarm_mj.observe.draw2d`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

import swarm_mj.observe.colors as colors
import swarm_mj.observe.framing as framing_mod
import swarm_mj.observe.move_layer as move_layer
from swarm_mj.observe.base import Frame, SceneInfo
from swarm_mj.observe.draw2d import FULL_OVERLAY, MIN_OVERLAY_PX, Overlay
from swarm_mj.observe.legend import legend_entries
from swarm_mj.observe.raster import even_size

DPI = 100.0  # pixels per inch of the figure: size in pixels / DPI = size in inches


def _rgb(c) -> tuple[float, float, float]:
    return tuple(float(v) / 255.0 for v in np.asarray(c)[:3])


class FinalPictureObserver:
    """Writes the last recorded frame as a PNG when the run closes.

    Args:
        path: the .png to write (parent folders are made).
        size: (width, height) in pixels, rounded down to even numbers (default 1600 x 1000:
            sharp on a full-screen slide).
        framing: "flock" (default; the flock's bounding box) or "arena" (the whole arena).
        overlay: which of title, clock, legend, scale bar to draw (default all); None =
            the map alone.
    """

    last_frame_only = True

    def __init__(self, path: str | Path, size: tuple[int, int] = (1600, 1000),
                 framing: str = "flock", overlay: Overlay | None = FULL_OVERLAY):
        if framing not in framing_mod.FRAMINGS:
            raise ValueError(f"framing {framing!r}: expected one of "
                             f"{', '.join(framing_mod.FRAMINGS)}")
        self.path = Path(path)
        self.size = even_size(size)
        self.framing = framing
        self.overlay = overlay
        self._scene: SceneInfo | None = None
        self._last: Frame | None = None

    def start(self, scene: SceneInfo) -> None:
        self._scene = scene

    def record(self, frame: Frame) -> None:
        self._last = frame

    def close(self, summary: dict) -> None:
        if self._scene is None:
            return
        from PIL import Image  # matplotlib's own dependency; the bytes imageio wrote

        img = render_final_picture(self._scene, self._last, self.size, self.framing,
                                   self.overlay)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        Image.fromarray(img).save(self.path)


def render_final_picture(scene: SceneInfo, frame: Frame | None, size: tuple[int, int],
                         framing: str = "flock",
                         overlay: Overlay | None = FULL_OVERLAY) -> np.ndarray:
    """(H, W, 3) uint8: ``frame`` (None: the arena alone) of ``scene`` drawn by matplotlib
    at ``size`` = (W, H) pixels."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from swarm_mj.observe.style import style_context

    w, h = size
    if min(w, h) < MIN_OVERLAY_PX:
        overlay = None
    with style_context(DPI):
        fig = Figure(figsize=(w / DPI, h / DPI), dpi=DPI)
        FigureCanvasAgg(fig)
        if overlay is None:
            map_frac, panel = 1.0, None
        elif w >= 1.2 * h:
            map_frac = 1.0 - max(0.24, min(160 / w, 1 / 3))
            panel = fig.add_axes((map_frac, 0.0, 1.0 - map_frac, 1.0))
        else:
            map_frac, panel = 1.0, None
        bottom = 0.0 if panel is not None or overlay is None else 0.16
        ax = fig.add_axes((0.0, bottom, map_frac, 1.0 - bottom))
        map_w, map_h = map_frac * w, (1.0 - bottom) * h
        box = _view_box(scene, frame, framing, map_w / map_h)
        _draw_map(ax, scene, frame, box, map_w)
        if overlay is not None and overlay.scale_bar:
            _scale_bar(ax, box, fig)
        if overlay is not None:
            if panel is None:
                panel = fig.add_axes((0.0, 0.0, 1.0, bottom))
            _draw_panel(panel, scene, frame, overlay, side="right" if map_frac < 1 else "bottom")
        fig.canvas.draw()
        return np.asarray(fig.canvas.buffer_rgba())[..., :3].copy()


def _view_box(scene: SceneInfo, frame: Frame | None, framing: str, aspect: float):
    arena = framing_mod.arena_box(scene.arena_size, scene.robot_radius)
    if framing == "arena" or frame is None or len(frame.poses) == 0:
        return framing_mod.fit_aspect(arena, aspect)
    xy = np.asarray(frame.poses, dtype=np.float64).reshape(-1, 3)[:, :2]
    return framing_mod.fit_aspect(framing_mod.flock_box(xy, scene.robot_radius), aspect)


def _draw_map(ax, scene: SceneInfo, frame: Frame | None, box, map_w_px: float) -> None:
    from matplotlib.collections import EllipseCollection, LineCollection
    from matplotlib.patches import Circle, Rectangle

    ax.set_xlim(box[0], box[1])
    ax.set_ylim(box[2], box[3])
    ax.set_aspect("equal")
    ax.set_axis_off()
    pt_per_m = map_w_px / (box[1] - box[0]) * 72.0 / DPI  # line widths are in points
    r = scene.robot_radius
    for ob in scene.obstacles:
        pos = np.asarray(ob["pos"], dtype=np.float64)[:2]
        if ob.get("kind") == "box":
            hx, hy = np.broadcast_to(np.asarray(ob["size"], dtype=np.float64), (2,))[:2]
            ax.add_patch(Rectangle((pos[0] - hx, pos[1] - hy), 2 * hx, 2 * hy, lw=0,
                                   color=_rgb(colors.OBSTACLE_RGB)))
        else:
            ax.add_patch(Circle(tuple(pos), float(np.ravel(ob["size"])[0]), lw=0,
                                color=_rgb(colors.OBSTACLE_RGB)))
    aw, ah = (float(v) for v in scene.arena_size)
    ax.add_patch(Rectangle((-aw / 2, -ah / 2), aw, ah, fill=False, lw=1.5,
                           edgecolor=_rgb(colors.WALL_RGB)))
    if frame is None or len(frame.poses) == 0:
        move_layer.draw_matplotlib(ax, scene, None)
        return
    poses = np.asarray(frame.poses, dtype=np.float64).reshape(-1, 3)
    xy = poses[:, :2]
    e = np.asarray(frame.connections, dtype=np.int64).reshape(-1, 2)
    if len(e):
        ax.add_collection(LineCollection(np.stack([xy[e[:, 0]], xy[e[:, 1]]], axis=1),
                                         colors=[_rgb(colors.CONNECTION_RGB)], linewidths=0.8,
                                         zorder=1))
    fills = colors.state_rgb(frame.robot_state) / 255.0
    outline = max(0.6, min(1.2, 0.04 * r * pt_per_m))
    ax.add_collection(EllipseCollection(
        2 * r, 2 * r, 0.0, units="xy", offsets=xy, offset_transform=ax.transData,
        facecolors=fills, edgecolors=[_rgb(colors.OUTLINE_RGB)], linewidths=outline, zorder=2,
    ))
    tip = xy + r * np.stack([np.cos(poses[:, 2]), np.sin(poses[:, 2])], axis=1)
    ax.add_collection(LineCollection(np.stack([xy, tip], axis=1),
                                     colors=[_rgb(colors.HEADING_RGB)], linewidths=0.7, zorder=3))
    links = np.asarray(frame.links, dtype=np.int64).reshape(-1, 3)
    if len(links):
        rgb = colors.PORT_RGB[links[:, 2] % len(colors.PORT_RGB)] / 255.0
        ax.add_collection(LineCollection(
            np.stack([xy[links[:, 0]], xy[links[:, 1]]], axis=1), colors=rgb,
            linewidths=max(1.5, 0.45 * r * pt_per_m), capstyle="round", zorder=4,
        ))
    move_layer.draw_matplotlib(ax, scene, frame)  # goal zones, objects, role marks


def _scale_bar(ax, box, fig) -> None:
    from mpl_toolkits.axes_grid1.anchored_artists import AnchoredSizeBar

    length = framing_mod.nice_length(0.22 * (box[1] - box[0]))
    bar = AnchoredSizeBar(ax.transData, length, framing_mod.length_label(length), "lower left",
                          pad=0.6, borderpad=0.8, sep=4, frameon=True,
                          size_vertical=0.012 * (box[3] - box[2]), color="#1e1e1e")
    bar.patch.set_facecolor("white")
    bar.patch.set_edgecolor("none")
    ax.add_artist(bar)


def _draw_panel(panel, scene: SceneInfo, frame: Frame | None, overlay: Overlay,
                side: str) -> None:
    from matplotlib.lines import Line2D

    panel.set_axis_off()
    panel.set_xlim(0, 1)
    panel.set_ylim(0, 1)
    entries = legend_entries(scene.port_names) + move_layer.role_entries(scene.role_names)
    handles = []
    for e in entries:
        c = _rgb(e.rgb)
        if e.kind in ("state", "role"):
            handles.append(Line2D([], [], ls="none", marker="o",
                                  markersize=11 if e.kind == "state" else 6,
                                  markerfacecolor=c, markeredgecolor=_rgb(colors.OUTLINE_RGB),
                                  label=e.label))
        else:
            handles.append(Line2D([], [], color=c, lw=4.0 if e.kind == "link" else 1.0,
                                  label=e.label))
    clock = f"t = {frame.sim_time:.1f} s" if frame is not None else ""
    layout = _layout_line(frame)
    if side == "right":
        panel.axvline(0.0, color="#c8c8c8", lw=1.0)
        y = 0.96
        if overlay.title and scene.experiment:
            panel.text(0.07, y, scene.experiment, weight="bold", size=15, va="top")
            y -= 0.045
        if overlay.title:
            rest = scene.title[len(scene.experiment):].strip(" ·") if scene.experiment else \
                scene.title
            panel.text(0.07, y, rest, size=12, va="top")
        if overlay.clock and clock:
            panel.text(0.07, 0.85, clock, size=16, va="top")
        if overlay.legend:
            panel.legend(handles=handles, loc="upper left", bbox_to_anchor=(0.02, 0.78),
                         fontsize=12, handlelength=2.2, labelspacing=0.7, borderaxespad=0.0)
        if overlay.clock and layout:
            panel.text(0.07, 0.04, layout, size=11, va="bottom", color="#555555")
    else:
        panel.axhline(1.0, color="#c8c8c8", lw=1.0)
        if overlay.title:
            panel.text(0.02, 0.8, scene.title, weight="bold", size=13, va="top")
        if overlay.clock and clock:
            panel.text(0.98, 0.8, clock, size=14, va="top", ha="right")
        if overlay.clock and layout:
            panel.text(0.98, 0.35, layout, size=10, va="top", ha="right", color="#555555")
        if overlay.legend:
            panel.legend(handles=handles, loc="lower left", bbox_to_anchor=(0.01, 0.02),
                         ncol=min(len(handles), 6), fontsize=11, handlelength=2.0,
                         columnspacing=1.2, borderaxespad=0.0)


def _layout_line(frame: Frame | None) -> str:
    """The structure's layout as one line (``link crossings 0, body extension 0.87``), from
    the frame's shape metrics (:mod:`swarm_mj.sim.shape`); "" when the frame has none."""
    if frame is None or "link_crossings" not in frame.metrics:
        return ""
    parts = [f"link crossings {int(frame.metrics['link_crossings'])}"]
    ext = frame.metrics.get("body_extension")
    if ext is not None and ext == ext:  # NaN: no chain of two links yet
        parts.append(f"body extension {float(ext):.2f}")
    return ", ".join(parts)
