"""Movable objects (boxes and cylinders the robots can push) and goal zones.

The ``[objects]`` tables are validated by :mod:`swarm_mj.world.object_specs` (no MuJoCo),
which also has their footprint geometry; here they are built into a world. In the
``wheeled`` fidelity an object is a MuJoCo free body resting on the floor under gravity
(the floor contact's friction is ``friction``); in the ``planar`` fidelity (no gravity,
like the planar robots) it has x, y and yaw joints whose Coulomb friction loss is what the
floor would give: ``friction * mass * g`` on x and y, and ``friction * mass * g * r / 2``
on yaw (r = the object's mean radius, a uniform pressure). Robots collide with objects in
both fidelities, and the IR ray cast sees them (:meth:`ObjectSet.see`).

:class:`ObjectSet` edits an ``MjSpec`` and imports MuJoCo when it does; importing this
module imports no MuJoCo.
"""

from __future__ import annotations

import math

import numpy as np

from swarm_mj import fpmath
from swarm_mj.world.object_specs import footprint_radius
from swarm_mj.world.robot_specs import BODY_BIT, FLOOR_BIT

GRAVITY = 9.81


def mean_radius(item: dict) -> float:
    """A typical radius of the footprint (for the yaw friction), m."""
    if item["kind"] == "box":
        return 0.5 * (item["size"][0] + item["size"][1])
    return float(item["size"][0])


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
        bits = {"contype": BODY_BIT, "conaffinity": BODY_BIT, "floor": FLOOR_BIT}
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
