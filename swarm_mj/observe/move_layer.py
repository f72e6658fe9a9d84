"""What locomotion adds to the pictures: roles, goal zones and movable objects.

One helper per renderer, each called by it with what it already has:

- :func:`draw_top_down` for the numpy canvas (:mod:`.draw2d`, the 2D video);
- :func:`draw_matplotlib` for the final picture (:mod:`.final_picture`);
- :func:`log_rerun` for the rerun recording (:mod:`.rerun_sink`).

Goal zones are pale green discs with a darker rim, objects are brown boxes / discs, and a
robot with a role carries a small disc of its role's colour (:data:`ROLE_RGB`, in role code
order) at its centre; the legend lists the roles (:func:`role_entries`).
"""

from __future__ import annotations

import numpy as np

from swarm_mj.observe.base import Frame, SceneInfo
from swarm_mj.observe.raster import draw_discs, draw_segments

#: Role colours, role code 1, 2, ... (cycled).
ROLE_RGB = np.array([(20, 20, 20), (230, 140, 0), (150, 40, 170), (0, 150, 160),
                     (200, 0, 90)], dtype=np.uint8)
GOAL_RGB = np.array((205, 240, 205), dtype=np.uint8)
GOAL_RIM_RGB = np.array((60, 150, 60), dtype=np.uint8)
OBJECT_RGB = np.array((150, 100, 50), dtype=np.uint8)


def role_rgb(codes: np.ndarray) -> np.ndarray:
    """(M, 3) uint8 colours of role codes (M,) >= 1."""
    return ROLE_RGB[(np.asarray(codes, dtype=np.int64) - 1) % len(ROLE_RGB)]


def role_entries(role_names) -> list:
    """Legend entries ``kind = "role"``, one per role (empty without roles)."""
    from swarm_mj.observe.legend import LegendEntry

    return [LegendEntry("role", name, tuple(int(c) for c in role_rgb([k + 1])[0]))
            for k, name in enumerate(role_names)]


def _corners(pose: np.ndarray, hx: float, hy: float) -> np.ndarray:
    """(4, 2) corners of a box of half extents hx, hy at pose (x, y, yaw)."""
    c, s = np.cos(pose[2]), np.sin(pose[2])
    local = np.array([[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy]])
    return pose[:2] + local @ np.array([[c, s], [-s, c]])


def draw_top_down(canvas, img: np.ndarray, frame: Frame, layer: str) -> None:
    """Draw on the map image ``img`` of a :class:`~.draw2d.TopDownCanvas`: ``layer``
    ``"under"`` (goal zones and objects, before the robots) or ``"over"`` (role marks)."""
    scene = canvas.scene
    if layer == "under":
        for goal in scene.goals:
            c = canvas._to_buf(np.asarray(goal["pos"], dtype=float)[:2])
            rad = float(goal["radius"]) * canvas.scale
            draw_discs(img, c, rad, GOAL_RIM_RGB)
            draw_discs(img, c, max(rad - 2.0, 0.5), GOAL_RGB)
        if frame.objects is not None:
            for spec, pose in zip(scene.objects, np.asarray(frame.objects), strict=False):
                if spec["kind"] == "box":
                    hx, hy = spec["size"][:2]
                    pts = canvas._to_buf(_corners(pose, hx, hy))
                    _fill_polygon(img, pts, OBJECT_RGB)
                    draw_segments(img, pts, np.roll(pts, -1, axis=0), 1.0,
                                  np.array((60, 40, 20), dtype=np.uint8))
                else:
                    draw_discs(img, canvas._to_buf(pose[:2]),
                               float(spec["size"][0]) * canvas.scale, OBJECT_RGB)
        return
    if frame.roles is None or canvas.robot_px < 2.5:
        return
    roles = np.asarray(frame.roles)
    who = np.flatnonzero(roles > 0)
    if len(who):
        centers = canvas._to_buf(np.asarray(frame.poses)[who, :2])
        draw_discs(img, centers, max(0.45 * canvas.robot_px, 1.5), role_rgb(roles[who]))


def _fill_polygon(img: np.ndarray, pts: np.ndarray, rgb: np.ndarray) -> None:
    """Fill the convex polygon ``pts`` (V, 2) pixel (col, row) in ``img`` (no anti-alias)."""
    h, w = img.shape[:2]
    c0, r0 = np.floor(pts.min(axis=0)).astype(int)
    c1, r1 = np.ceil(pts.max(axis=0)).astype(int)
    c0, r0, c1, r1 = max(c0, 0), max(r0, 0), min(c1, w), min(r1, h)
    if c1 <= c0 or r1 <= r0:
        return
    cols, rows = np.meshgrid(np.arange(c0, c1) + 0.5, np.arange(r0, r1) + 0.5)
    nxt = np.roll(pts, -1, axis=0)
    area = np.sum(pts[:, 0] * nxt[:, 1] - nxt[:, 0] * pts[:, 1])  # orientation
    inside = np.ones(cols.shape, dtype=bool)
    for a, b in zip(pts, nxt, strict=True):
        cross = (b[0] - a[0]) * (rows - a[1]) - (b[1] - a[1]) * (cols - a[0])
        inside &= cross * np.sign(area) >= 0
    img[r0:r1, c0:c1][inside] = rgb


def draw_matplotlib(ax, scene: SceneInfo, frame: Frame | None) -> None:
    """Goal zones, objects and role marks on the final picture's map axes ``ax``."""
    from matplotlib.patches import Circle, Polygon

    for goal in scene.goals:
        ax.add_patch(Circle(tuple(np.asarray(goal["pos"], dtype=float)[:2]),
                            float(goal["radius"]), facecolor=tuple(GOAL_RGB / 255.0),
                            edgecolor=tuple(GOAL_RIM_RGB / 255.0), lw=1.2, zorder=0.5))
    if frame is None:
        return
    if frame.objects is not None:
        for spec, pose in zip(scene.objects, np.asarray(frame.objects), strict=False):
            if spec["kind"] == "box":
                patch = Polygon(_corners(pose, *spec["size"][:2]), closed=True)
            else:
                patch = Circle(tuple(pose[:2]), float(spec["size"][0]))
            patch.set(facecolor=tuple(OBJECT_RGB / 255.0), edgecolor=(0.25, 0.15, 0.1),
                      lw=0.8, zorder=1.5)
            ax.add_patch(patch)
    if frame.roles is not None:
        roles = np.asarray(frame.roles)
        who = np.flatnonzero(roles > 0)
        if len(who):
            xy = np.asarray(frame.poses)[who, :2]
            ax.scatter(xy[:, 0], xy[:, 1], s=18, c=role_rgb(roles[who]) / 255.0,
                       zorder=5, linewidths=0)


def log_rerun(rr, rec, scene: SceneInfo, frame: Frame | None, static: bool) -> None:
    """Static: the goal zones (``world/goals``); per frame: objects (``world/objects``)
    and role marks with their names (``world/roles``)."""
    if static:
        if scene.goals:
            rec.log("world/goals", rr.Points2D(
                [np.asarray(g["pos"], dtype=float)[:2] for g in scene.goals],
                radii=[float(g["radius"]) for g in scene.goals],
                colors=[tuple(int(c) for c in GOAL_RGB)]), static=True)
        return
    if frame.objects is not None and len(scene.objects):
        poses = np.asarray(frame.objects)
        boxes = [k for k, o in enumerate(scene.objects) if o["kind"] == "box"]
        cyls = [k for k, o in enumerate(scene.objects) if o["kind"] != "box"]
        if boxes:
            rec.log("world/objects/boxes", rr.Boxes2D(
                centers=poses[boxes, :2],
                half_sizes=[scene.objects[k]["size"][:2] for k in boxes],
                colors=[tuple(int(c) for c in OBJECT_RGB)]))
        if cyls:
            rec.log("world/objects/cylinders", rr.Points2D(
                poses[cyls, :2], radii=[float(scene.objects[k]["size"][0]) for k in cyls],
                colors=[tuple(int(c) for c in OBJECT_RGB)]))
    if frame.roles is not None and scene.role_names:
        roles = np.asarray(frame.roles)
        who = np.flatnonzero(roles > 0)
        rec.log("world/roles", rr.Points2D(
            np.asarray(frame.poses)[who, :2], radii=0.4 * scene.robot_radius,
            colors=role_rgb(roles[who]) if len(who) else None,
            labels=[scene.role_names[int(c) - 1] for c in roles[who]]))
