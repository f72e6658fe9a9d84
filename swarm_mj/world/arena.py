"""The arena builder: floor, walls, obstacles, lights, the "top" camera and N robots, as one
``mujoco.MjSpec``; and the seeded, non-overlapping placement of the robots."""

from __future__ import annotations

import math

import mujoco
import numpy as np

from swarm_mj.errors import UserError
from swarm_mj.world.config import WorldConfig
from swarm_mj.world.robot import add_floor_pairs, add_robot
from swarm_mj.world.robot_specs import BODY_BIT, FLOOR_BIT, ROBOT_RADIUS

WALL_THICKNESS = 0.02
WALL_HALF_HEIGHT = 0.05
OBSTACLE_HALF_HEIGHT = 0.05
#: Minimum free gap between placed robots, and between a robot and an obstacle (m).
PLACEMENT_GAP = 0.004


def _blocked(x: np.ndarray, y: np.ndarray, cfg: WorldConfig) -> np.ndarray:
    """True where a disc centred at (x, y) would come within the gap of an obstacle."""
    clear = ROBOT_RADIUS + PLACEMENT_GAP
    out = np.zeros(np.shape(x), dtype=bool)
    for ob in cfg.obstacles:
        ox, oy = ob["pos"]
        if ob["kind"] == "cylinder":
            out |= np.hypot(x - ox, y - oy) < ob["radius"] + clear
        else:
            hx, hy = ob["size"]
            dx = np.maximum(np.abs(x - ox) - hx, 0.0)
            dy = np.maximum(np.abs(y - oy) - hy, 0.0)
            out |= np.hypot(dx, dy) < clear
    return out


def _centre_box(cfg: WorldConfig) -> tuple[float, float]:
    """Half extents of the rectangle the robot centres may lie in."""
    w, h = cfg.region
    if cfg.walls and (w > cfg.arena_size[0] + 1e-12 or h > cfg.arena_size[1] + 1e-12):
        raise UserError("config", "world.placement_size", f"{w} x {h} m",
                        f"a region inside the {cfg.arena_size[0]} x {cfg.arena_size[1]} m arena")
    return (w / 2 - ROBOT_RADIUS, h / 2 - ROBOT_RADIUS)


def lattice_sites(cfg: WorldConfig) -> np.ndarray:
    """(K, 2) centres of a hexagonal packing at spacing 2R + gap inside the region, off the
    obstacles. K is the number of robots that the placement promises to fit."""
    ax, ay = _centre_box(cfg)
    d = 2 * ROBOT_RADIUS + PLACEMENT_GAP
    if ax < 0 or ay < 0:
        return np.zeros((0, 2))
    dy = d * math.sqrt(3) / 2
    rows = int(math.floor(2 * ay / dy + 1e-9)) + 1
    pts = []
    for r in range(rows):
        y = -ay + r * dy
        x0 = -ax + (d / 2 if r % 2 else 0.0)
        cols = int(math.floor((ax - x0) / d + 1e-9)) + 1 if x0 <= ax else 0
        xs = x0 + d * np.arange(cols)
        pts.append(np.column_stack([xs, np.full(cols, y)]))
    sites = np.concatenate(pts) if pts else np.zeros((0, 2))
    return sites[~_blocked(sites[:, 0], sites[:, 1], cfg)]


def place_robots(cfg: WorldConfig, rng: np.random.Generator) -> np.ndarray:
    """(N, 3) poses x, y, yaw: discs inside the region, off the obstacles, no two within
    ``PLACEMENT_GAP``. Dart throwing with a hash grid (O(N) expected); if that stalls (dense
    requests), N random sites of the hexagonal lattice. Raises ``UserError`` if N > K."""
    n = cfg.n_robots
    sites = lattice_sites(cfg)
    k = len(sites)
    if n > k:
        w, h = cfg.region
        raise UserError("config", "world.n_robots", str(n),
                        f"at most {k} robots fit in the {w:g} x {h:g} m placement region")
    if n == 0:
        return np.zeros((0, 3))
    ax, ay = _centre_box(cfg)
    d = 2 * ROBOT_RADIUS + PLACEMENT_GAP
    xy = None
    if n <= 0.3 * k:
        xy = _darts(n, ax, ay, d, cfg, rng, budget=30 * n + 1000)
    if xy is None:
        xy = sites[np.sort(rng.choice(k, size=n, replace=False))]
    yaw = rng.uniform(-math.pi, math.pi, size=n)
    return np.column_stack([xy, yaw])


def _darts(n, ax, ay, d, cfg, rng, budget):
    grid: dict[tuple[int, int], int] = {}
    out = np.empty((n, 2))
    m = 0
    d2 = d * d
    for _ in range(budget // 256 + 1):
        cand = rng.uniform((-ax, -ay), (ax, ay), size=(256, 2))
        ok = ~_blocked(cand[:, 0], cand[:, 1], cfg)
        for x, y in cand[ok]:
            cx, cy = int(math.floor(x / d)), int(math.floor(y / d))
            free = True
            for i in (cx - 1, cx, cx + 1):
                for j in (cy - 1, cy, cy + 1):
                    q = grid.get((i, j))
                    if q is not None and (out[q, 0] - x) ** 2 + (out[q, 1] - y) ** 2 < d2:
                        free = False
                        break
                if not free:
                    break
            if free:
                grid[(cx, cy)] = m  # cell side d: at most one centre per cell
                out[m] = (x, y)
                m += 1
                if m == n:
                    return out
    return None


def build_spec(cfg: WorldConfig, poses: np.ndarray, physics_only: bool = False,
               simple: bool = False) -> mujoco.MjSpec:
    """The whole scene as an ``MjSpec`` (not compiled). Robot i is named ``r<i>_...``.

    ``physics_only``: without the robots' visual-only geoms, rangefinders and IR sites
    (``robot.add_robot``, :func:`physics_parts`); same dynamics. ``simple``: the robots'
    stand-ins of ``world.fast_compile`` (``robot.add_robot``), not the robots."""
    spec = mujoco.MjSpec()
    spec.modelname = f"swarm_{cfg.fidelity}_{len(poses)}"
    spec.compiler.degree = False
    spec.option.timestep = cfg.dt
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    if cfg.fidelity == "planar":
        spec.option.gravity = [0.0, 0.0, 0.0]  # no z dof: gravity would do nothing anyway
    else:
        # Newton converges in one iteration per island from a cold start as from a warm one
        # (each robot is its own island); the warm start's extra cost evaluation was ~a
        # quarter of the constraint solve (docs/performance.md, "A lighter wheeled robot")
        spec.option.disableflags |= mujoco.mjtDisableBit.mjDSBL_WARMSTART
    W, H = cfg.arena_size
    wb = spec.worldbody
    wb.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE,
                size=[W / 2 + 0.1, H / 2 + 0.1, 0.05], rgba=[0.82, 0.82, 0.8, 1],
                contype=FLOOR_BIT, conaffinity=FLOOR_BIT)
    bits = dict(contype=BODY_BIT, conaffinity=BODY_BIT, condim=3,
                friction=[0.5, 0.005, 0.0001])
    if cfg.walls:
        t = WALL_THICKNESS / 2
        for name, pos, size in (
            ("wall_east", [W / 2 + t, 0], [t, H / 2 + 2 * t]),
            ("wall_west", [-W / 2 - t, 0], [t, H / 2 + 2 * t]),
            ("wall_north", [0, H / 2 + t], [W / 2, t]),
            ("wall_south", [0, -H / 2 - t], [W / 2, t]),
        ):
            # one static body per wall: with the walls on the world body, its bounding box
            # spans the arena and every robot is a broad-phase candidate against it (a
            # third of the collision time at N = 1000); same contacts, same results
            wall = wb.add_body(name=name)
            wall.add_geom(name=name, type=mujoco.mjtGeom.mjGEOM_BOX,
                          pos=[pos[0], pos[1], WALL_HALF_HEIGHT],
                          size=[size[0], size[1], WALL_HALF_HEIGHT],
                          rgba=[0.45, 0.45, 0.5, 1], **bits)
    for i, ob in enumerate(cfg.obstacles):
        x, y = ob["pos"]
        if ob["kind"] == "box":
            wb.add_geom(name=f"obstacle{i}", type=mujoco.mjtGeom.mjGEOM_BOX,
                        pos=[x, y, OBSTACLE_HALF_HEIGHT],
                        size=[ob["size"][0], ob["size"][1], OBSTACLE_HALF_HEIGHT],
                        rgba=[0.6, 0.4, 0.3, 1], **bits)
        else:
            wb.add_geom(name=f"obstacle{i}", type=mujoco.mjtGeom.mjGEOM_CYLINDER,
                        pos=[x, y, OBSTACLE_HALF_HEIGHT],
                        size=[ob["radius"], OBSTACLE_HALF_HEIGHT, 0],
                        rgba=[0.6, 0.4, 0.3, 1], **bits)
    span = max(W, H)
    wb.add_light(name="sun", pos=[0, 0, 2 * span], dir=[0, 0, -1],
                 type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL, diffuse=[0.7, 0.7, 0.7])
    fovy = 45.0
    z = 1.1 * (span / 2) / math.tan(math.radians(fovy / 2))
    wb.add_camera(name="top", pos=[0, 0, z], quat=[1, 0, 0, 0], fovy=fovy)
    spec.stat.center = [0, 0, 0]
    spec.stat.extent = span
    visuals, sites = physics_parts(cfg.fidelity) if physics_only else (True, True)
    add_robots(spec, poses, cfg.fidelity, cfg.ir_range, visuals=visuals, sites=sites,
               simple=simple)
    if cfg.fidelity == "wheeled":
        add_floor_pairs(spec, len(poses))
    spec.memory = memory_bytes(len(poses), cfg.fidelity)
    return spec


def physics_parts(fidelity: str) -> tuple[bool, bool]:
    """(visuals, sites) of a robot in the physics model: neither. The IR sites are posed by
    ``World`` from the body pose (the same arithmetic as MuJoCo's, bit for bit, checked by
    tests/world/test_physics_model.py; both robots turn about z only)."""
    return (False, False)


def memory_bytes(n: int, fidelity: str) -> int:
    """The size of MjData's arena (``<size memory=...>``) for ``n`` robots.

    Measured (``data.maxuse_arena`` after 20 ticks of random driving, sparse and packed
    scenes, docs/performance.md "10,000 robots"): the high-water mark is MuJoCo's broad
    phase, ~4 bytes x nbody^2 (its pair buffer is sized for every body pair), plus
    < 2 KiB per body for contacts and constraints. MuJoCo's default grows faster still
    (509 MiB at N = 1000, "Could not allocate memory" at 10,000). Here: 5 nbody^2 +
    16 KiB nbody + 32 MiB; planar 10,000 robots ~0.7 GiB, wheeled (3 bodies each) ~4.7 GiB
    (virtual: only what a step uses is touched)."""
    nbody = n * (1 if fidelity == "planar" else 3) + 5  # + world and 4 wall bodies
    # (wheeled: the wheel bodies are outside the broad phase since the floor pairs; the
    # arena is still sized for all bodies)
    return 5 * nbody * nbody + 16 * 1024 * nbody + 32 * 1024 * 1024


def add_robots(spec: mujoco.MjSpec, poses: np.ndarray, fidelity: str, ir_range: float,
               digits: int = 2, per_mid: int | None = None, visuals: bool = True,
               sites: bool = True, simple: bool = False) -> None:
    """Add robot i at ``poses[i]`` (named ``r<i>_...``) to ``spec``, in index order.

    Every ``add_body``/``add_geom``/``add_site``/``add_joint`` of an ``MjSpec`` rebuilds the
    spec's element lists (``mjCModel::MakeTreeLists``, a walk of the whole tree), so adding
    robot after robot to one spec is O(N^2): 1.2 s for 1000 robots, 178 s for 10,000; an
    ``attach`` costs O(size of the target spec). So the robots are built in small specs
    ("leaves") of L = 10**digits consecutive robots, L at a time: robots 0..L-1 named
    ``<i>_...``, attached to ``spec`` with the prefix ``r``; the leaf of group g >= 1 (robots
    gL..gL+L-1) named ``<i mod L, digits wide>_...``, attached with the prefix ``<g>`` to a
    "mid" spec of ``per_mid`` (default ~sqrt(N/L)) consecutive groups, attached to ``spec``
    with the prefix ``r``: names come out ``r<g><i mod L>_... = r<i>_...``. Each attach goes
    through an identity frame. The compiled model is byte-for-byte the one built robot by
    robot (same elements, names, order and values; tests/world/test_build.py); its MJCF
    has one empty default class per leaf and mid (``r...obots<k>``)."""
    n = len(poses)
    leaf = 10 ** digits
    if n <= leaf:
        for i, (x, y, yaw) in enumerate(poses):
            add_robot(spec, i, float(x), float(y), float(yaw), fidelity, ir_range,
                            visuals=visuals, sites=sites, simple=simple)
        return

    def new_spec(default: str) -> mujoco.MjSpec:
        sub = mujoco.MjSpec()
        sub.compiler.degree = False
        sub.default.name = default  # unique: attached copies of "main" would clash in MJCF
        return sub

    def leaf_spec(start: int, names) -> mujoco.MjSpec:
        sub = new_spec(f"obots{start}")
        for i in range(start, min(n, start + leaf)):
            x, y, yaw = poses[i]
            add_robot(sub, i, float(x), float(y), float(yaw), fidelity, ir_range,
                            prefix=names(i), visuals=visuals, sites=sites, simple=simple)
        return sub

    spec.attach(leaf_spec(0, lambda i: f"{i}_"), prefix="r", frame=spec.worldbody.add_frame())
    ngroups = (n - 1) // leaf  # groups 1..ngroups
    per_mid = per_mid or max(1, round(math.sqrt(ngroups)))
    for g0 in range(1, ngroups + 1, per_mid):
        mid = new_spec(f"obots_{g0}")
        for g in range(g0, min(ngroups + 1, g0 + per_mid)):
            sub = leaf_spec(g * leaf, lambda i: f"{i % leaf:0{digits}d}_")
            mid.attach(sub, prefix=str(g), frame=mid.worldbody.add_frame())
        spec.attach(mid, prefix="r", frame=spec.worldbody.add_frame())
