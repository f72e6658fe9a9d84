"""Movable objects (boxes and cylinders the robots can push) and goal zones.

``[objects] items`` lists the objects (``docs/experiments.md``)::

    items = [{kind = "box", pos = [0.0, 0.0], size = [0.15, 0.15, 0.04], mass = 0.5,
              friction = 0.4, yaw = 0.0},
             {kind = "cylinder", pos = [1.0, 0.0], radius = 0.1, height = 0.08, mass = 0.3}]
    goals = [{pos = [3.0, 0.0], radius = 0.4}]

Sizes are half extents for a box (hx, hy, hz), radius and full height for a cylinder, m;
``mass`` kg; ``friction`` the sliding friction coefficient against the floor. In the
``wheeled`` fidelity an object is a MuJoCo free body resting on the floor under gravity
(the floor contact's friction is ``friction``); in the ``planar`` fidelity (no gravity,
like the planar robots) it has x, y and yaw joints whose Coulomb friction loss is what the
floor would give: ``friction * mass * g`` on x and y, and ``friction * mass * g * r / 2``
on yaw (r = the object's mean radius, a uniform pressure). Robots collide with objects in
both fidelities, and the IR ray cast sees them (:meth:`ObjectSet.see`).

The validation functions import no MuJoCo; :func:`add_objects` edits an ``MjSpec``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from swarm_mj import fpmath
from swarm_mj.errors import UserError, check_known_keys

GRAVITY = 9.81
#: The lowest object, m: its top must rise above the plane of the robots' IR sensors
#: (``robot.IR_HEIGHT`` = 0.035 m) for the analytic ray cast, which treats an object as a
#: prism of its footprint, to see exactly what MuJoCo's rangefinders see.
MIN_HEIGHT = 0.04
_ITEM_KEYS = {"box": {"kind", "pos", "size", "mass", "friction", "yaw"},
              "cylinder": {"kind", "pos", "radius", "height", "mass", "friction", "yaw"}}


def _num(source: str, key: str, value: Any, low: float, what: str = "a number") -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(
            value) or value < low:
        raise UserError(source, key, f"{value!r} ({type(value).__name__})",
                        f"{what} >= {low:g}")
    return float(value)


def _vec(source: str, key: str, value: Any, n: int, low: float, what: str) -> tuple:
    if not isinstance(value, (list, tuple)) or len(value) != n:
        raise UserError(source, key, f"{value!r} ({type(value).__name__})", what)
    return tuple(_num(source, f"{key}[{i}]", v, low) for i, v in enumerate(value))


def check_item(source: str, key: str, item: Any) -> dict:
    """One ``[objects] items`` table, validated; defaults: mass 0.5 kg, friction 0.4, yaw 0."""
    if not isinstance(item, dict):
        raise UserError(source, key, f"{item!r} ({type(item).__name__})",
                        "a table {kind, pos, size | radius + height, mass, friction}")
    kind = item.get("kind")
    if kind not in _ITEM_KEYS:
        raise UserError(source, f"{key}.kind", repr(kind), "'box' or 'cylinder'")
    check_known_keys(source, key, item, _ITEM_KEYS[kind])
    out = {"kind": kind,
           "pos": _vec(source, f"{key}.pos", item.get("pos"), 2, -1e6, "a pair [x, y] in m"),
           "mass": _num(source, f"{key}.mass", item.get("mass", 0.5), 1e-3, "a mass in kg"),
           "friction": _num(source, f"{key}.friction", item.get("friction", 0.4), 0.0),
           "yaw": _num(source, f"{key}.yaw", item.get("yaw", 0.0), -1e6)}
    if kind == "box":
        out["size"] = _vec(source, f"{key}.size", item.get("size"), 3, 0.005,
                           "half extents [hx, hy, hz] in m")
        if 2.0 * out["size"][2] < MIN_HEIGHT:
            raise UserError(source, f"{key}.size[2]", f"{out['size'][2]:g}",
                            f"a half height >= {MIN_HEIGHT / 2:g} m (the object must rise "
                            "above the robots' IR sensors)")
    else:
        r = _num(source, f"{key}.radius", item.get("radius"), 0.005, "a radius in m")
        h = _num(source, f"{key}.height", item.get("height", 0.08), MIN_HEIGHT,
                 "a height in m (the object must rise above the robots' IR sensors)")
        out["size"] = (r, h / 2.0)
    return out


def check_goal(source: str, key: str, goal: Any) -> dict:
    """One ``[objects] goals`` table: ``{pos = [x, y], radius}``, m."""
    if not isinstance(goal, dict):
        raise UserError(source, key, f"{goal!r} ({type(goal).__name__})",
                        "a table {pos = [x, y], radius}")
    check_known_keys(source, key, goal, {"pos", "radius"}, "pos, radius")
    return {"pos": _vec(source, f"{key}.pos", goal.get("pos"), 2, -1e6, "a pair [x, y] in m"),
            "radius": _num(source, f"{key}.radius", goal.get("radius"), 0.01, "a radius in m")}


def footprint_radius(item: dict) -> float:
    """The radius of the disc that covers the object's footprint, m."""
    if item["kind"] == "box":
        return float(math.hypot(item["size"][0], item["size"][1]))
    return float(item["size"][0])


def mean_radius(item: dict) -> float:
    """A typical radius of the footprint (for the yaw friction), m."""
    if item["kind"] == "box":
        return 0.5 * (item["size"][0] + item["size"][1])
    return float(item["size"][0])


def _obstacle_gap(x: float, y: float, obstacle: dict) -> float:
    """Distance from the point ``(x, y)`` to a static obstacle's footprint (an axis-aligned
    box of half extents ``size``, or a disc of ``radius``), m; 0 inside it."""
    ox, oy = obstacle["pos"]
    if obstacle["kind"] == "box":
        hx, hy = obstacle["size"]
        return math.hypot(max(abs(x - ox) - hx, 0.0), max(abs(y - oy) - hy, 0.0))
    return max(math.hypot(x - ox, y - oy) - obstacle["radius"], 0.0)


def check_placement(source: str, items, arena_size, obstacles) -> None:
    """Objects inside the arena and clear of each other and of the static obstacles (the
    disc that covers each object's footprint; one-line error otherwise)."""
    w, h = (float(v) / 2.0 for v in arena_size)
    for k, it in enumerate(items):
        x, y = it["pos"]
        r = footprint_radius(it)
        if abs(x) + r > w or abs(y) + r > h:
            raise UserError(source, f"objects.items[{k}].pos", f"[{x:g}, {y:g}]",
                            f"a position whose object fits inside the {2 * w:g} x {2 * h:g} "
                            "m arena")
        for j in range(k):
            o = items[j]
            if math.hypot(x - o["pos"][0], y - o["pos"][1]) < r + footprint_radius(o):
                raise UserError(source, f"objects.items[{k}].pos", f"[{x:g}, {y:g}]",
                                f"a position clear of objects.items[{j}]")
        for j, obstacle in enumerate(obstacles):
            if _obstacle_gap(x, y, obstacle) < r:
                raise UserError(source, f"objects.items[{k}].pos", f"[{x:g}, {y:g}]",
                                f"a position clear of world.obstacles[{j}]")


def placement_config(cfg):
    """``cfg`` (a WorldConfig) with every object's footprint disc added to the obstacles,
    for placing the robots clear of the objects (``cfg`` itself when it has no objects)."""
    if not cfg.objects:
        return cfg
    from dataclasses import replace

    discs = tuple({"kind": "cylinder", "pos": tuple(it["pos"]),
                   "radius": footprint_radius(it) + 0.01} for it in cfg.objects)
    return replace(cfg, obstacles=tuple(cfg.obstacles) + discs)


class ObjectSet:
    """The movable objects of one world: added to its ``MjSpec``, then bound to the compiled
    model. ``items``: the validated ``[objects] items`` tables."""

    def __init__(self, spec, items, fidelity: str, bits: dict):
        import mujoco

        self.items = tuple(items)
        self.fidelity = fidelity
        wb = spec.worldbody
        for k, it in enumerate(self.items):
            x, y = it["pos"]
            hz = it["size"][2] if it["kind"] == "box" else it["size"][1]
            yaw = it["yaw"]
            body = wb.add_body(name=f"object{k}", pos=[x, y, hz + 1e-4],
                               quat=[math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)])
            if fidelity == "wheeled":
                body.add_freejoint(name=f"object{k}_free")
            else:  # planar: x, y, yaw with the floor's Coulomb friction as friction loss
                fl = it["friction"] * it["mass"] * GRAVITY
                for axis, jname, jtype in (([1, 0, 0], "x", mujoco.mjtJoint.mjJNT_SLIDE),
                                           ([0, 1, 0], "y", mujoco.mjtJoint.mjJNT_SLIDE),
                                           ([0, 0, 1], "yaw", mujoco.mjtJoint.mjJNT_HINGE)):
                    loss = fl * (mean_radius(it) / 2.0 if jname == "yaw" else 1.0)
                    body.add_joint(name=f"object{k}_{jname}", type=jtype, axis=axis,
                                   frictionloss=loss)
            geom = dict(name=f"object{k}", mass=it["mass"], rgba=[0.6, 0.4, 0.2, 1],
                        friction=[it["friction"], 0.005, 0.0001], condim=3,
                        contype=bits["contype"], conaffinity=bits["conaffinity"])
            if fidelity == "wheeled":  # rests on the floor; its own friction rules there
                geom["contype"] |= bits["floor"]  # (MuJoCo takes the larger of two geoms'
                geom["conaffinity"] |= bits["floor"]  # friction, unless one has priority)
                geom["priority"] = 2
            if it["kind"] == "box":
                body.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=list(it["size"]), **geom)
            else:
                body.add_geom(type=mujoco.mjtGeom.mjGEOM_CYLINDER,
                              size=[it["size"][0], it["size"][1], 0], **geom)
        self._body = np.zeros(0, dtype=np.int64)

    @classmethod
    def build(cls, spec, cfg) -> ObjectSet | None:
        """The objects of ``cfg`` (a WorldConfig) added to ``spec``, or None if it has none."""
        if not cfg.objects:
            return None
        from swarm_mj.world import robot

        bits = {"contype": robot.BODY_BIT, "conaffinity": robot.BODY_BIT,
                "floor": robot.FLOOR_BIT}
        return cls(spec, cfg.objects, cfg.fidelity, bits)

    def bind(self, model) -> None:
        """Resolve the objects' body ids in the compiled ``model`` (once)."""
        import mujoco

        self._body = np.array([mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, f"object{k}")
                               for k in range(len(self.items))], dtype=np.int64)

    def poses(self, data) -> np.ndarray:
        """(K, 3) x, y (m), yaw (rad) of the objects, from ``data`` (an ``MjData``)."""
        pos = data.xpos[self._body][:, :2]
        mat = data.xmat[self._body].reshape(-1, 3, 3)
        yaw = fpmath.arctan2(mat[:, 1, 0], mat[:, 0, 0])
        return np.column_stack([pos, yaw])

    def see(self, data, origins: np.ndarray, dirs: np.ndarray, ranges: np.ndarray,
            max_range: float) -> np.ndarray:
        """IR readings ``ranges`` (N, S) with the objects added: rays ``origins``, ``dirs``
        (N, S, 2) against every object's footprint (oriented rectangle or circle)."""
        if not len(self.items):
            return ranges
        out = ranges.copy()
        d = dirs / np.maximum(np.sqrt(fpmath.dot(dirs, dirs))[..., None], 1e-300)
        for it, pose in zip(self.items, self.poses(data), strict=True):
            reach = footprint_radius(it) + max_range
            near = np.hypot(*(origins[:, 0, :] - pose[:2]).T) <= reach + 0.2
            if not near.any():
                continue
            o, dd = origins[near] - pose[:2], d[near]
            if it["kind"] == "box":
                t = ray_box(o, dd, pose[2], it["size"][0], it["size"][1])
            else:
                t = ray_disc(o, dd, it["size"][0])
            out[near] = np.minimum(out[near], np.minimum(t, max_range))
        return out


def ray_disc(o: np.ndarray, d: np.ndarray, r: float) -> np.ndarray:
    """Distance along unit rays (origins ``o`` relative to the disc's centre, directions
    ``d``, both (..., 2)) to a circle of radius ``r``: the smallest root >= 0, or inf."""
    b = fpmath.dot(o, d)
    c = fpmath.dot(o, o) - r * r
    disc = b * b - c
    sq = np.sqrt(np.maximum(disc, 0.0))
    t0, t1 = -b - sq, -b + sq
    t = np.where(t0 >= 0, t0, np.where(t1 >= 0, t1, np.inf))
    return np.where(disc >= 0, t, np.inf)


def ray_box(o: np.ndarray, d: np.ndarray, yaw: float, hx: float, hy: float) -> np.ndarray:
    """Distance along unit rays (origins ``o`` relative to the box's centre, directions
    ``d``, (..., 2)) to a rectangle of half extents hx, hy turned by ``yaw``: >= 0, or inf."""
    c, s = math.cos(yaw), math.sin(yaw)
    rot = np.array([[c, -s], [s, c]])  # local -> world; world -> local is its transpose
    ol, dl = fpmath.matmul(o, rot), fpmath.matmul(d, rot)
    half = np.array([hx, hy])
    with np.errstate(divide="ignore", invalid="ignore"):
        ta, tb = (-half - ol) / dl, (half - ol) / dl
    par = dl == 0
    inside = np.abs(ol) <= half
    tmin = np.where(par, np.where(inside, -np.inf, np.inf), np.minimum(ta, tb))
    tmax = np.where(par, np.where(inside, np.inf, -np.inf), np.maximum(ta, tb))
    t_in, t_out = tmin.max(axis=-1), tmax.min(axis=-1)
    t = np.where(t_in >= 0, t_in, np.where(t_out >= 0, t_out, np.inf))
    return np.where(t_in <= t_out, t, np.inf)
