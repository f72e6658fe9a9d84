"""The ``[objects]`` tables, validated, and the geometry of their footprints: plain Python,
no MuJoCo (the config's checks read them; :mod:`swarm_mj.world.objects` builds the objects
in MuJoCo).

``[objects] items`` lists the objects (``docs/experiments.md``)::

    items = [{kind = "box", pos = [0.0, 0.0], size = [0.15, 0.15, 0.04], mass = 0.5,
              friction = 0.4, yaw = 0.0},
             {kind = "cylinder", pos = [1.0, 0.0], radius = 0.1, height = 0.08, mass = 0.3}]
    goals = [{pos = [3.0, 0.0], radius = 0.4}]

Sizes are half extents for a box (hx, hy, hz), radius and full height for a cylinder, m;
``mass`` kg; ``friction`` the sliding friction coefficient against the floor. A validated
item is ``{kind, pos, mass, friction, yaw, size}`` with ``size`` (hx, hy, hz) for a box and
(radius, half height) for a cylinder.
"""

from __future__ import annotations

import math
from typing import Any

from swarm_mj.errors import UserError, check_known_keys

#: The lowest object, m: its top must rise above the plane of the robots' IR sensors
#: (``robot_specs.IR_HEIGHT`` = 0.035 m) for the analytic ray cast, which treats an object
#: as a prism of its footprint, to see exactly what MuJoCo's rangefinders see.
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
