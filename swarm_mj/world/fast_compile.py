"""Compile a large planar scene in O(N): the model ``spec.compile()`` gives, without its
O(N^2) constants pass.

``spec.compile()`` ends in MuJoCo's ``mj_setConst``, whose ``set0`` solves ``M x = b`` over
all nv = 3N dofs for every body, joint and actuator (``body_invweight0``,
``dof_invweight0``, ``actuator_acc0``; a dense Jacobian and a dense solve each): O(N^2),
14 s of a 16 s build at N = 10,000. It skips the solves for "simple" bodies (inertial
frame at the body origin, axis-aligned slides only). :func:`compile_planar` builds the model
from three cheap parts:

1. the scene with every robot replaced by a simple stand-in
   (``robot.add_robot(simple=True)``: the same names, geoms, actuators and placements;
   inertial frame at the origin, slides along the body axes, a slide for the yaw), compiled
   (O(N));
2. the real robots in leaves of :data:`LEAF` consecutive robots, each leaf compiled alone
   (O(N L));
3. the stand-in's binary model (``mj_saveModel``: a header, the sizes, the option, visual
   and statistic structs, then every array of ``MJMODEL_POINTERS`` in order, unpadded) with
   the real robots' rows written in from the leaves, the sparse-inertia structure that
   differs (simple bodies have a diagonal reduced inertia: ``nC`` and three arrays change
   size) rebuilt from them, and the sizes ``nC`` and ``nbuffer`` set to match; loaded; then
   the constants of ``mj_setConst`` that mix all bodies (``stat.meaninertia``,
   ``stat.meansize``, ``cam_poscom0``, ``light_poscom0``) computed as it computes them.

Why the leaves give the bits of the whole scene: each robot is its own kinematic tree, so
M is block diagonal and every solve and product of ``set0`` for a robot's body, joints and
actuators involves its own 3 dofs only; the dense loops over the other dofs add exact zeros.
What could differ is the grouping of MuJoCo's 4-wide dot products, which depends on a dof's
index mod 4: leaf g starts at dof 3 L g, a multiple of 4 (L = 100), and ends where the
scene's dofs end or 3 L dofs later, so each robot's dofs sit at the same place mod 4 and
relative to the tail in both. The result is checked byte for byte against
``spec.compile()`` (``mj_saveModel`` bytes; tests/world/test_fast_compile.py, and at
N = 10,000 by ``scripts/fast_compile_check.py``). Every step checks what it assumes (the
layout of the binary model, the model's structure) and :func:`compile_planar` returns None
when a check fails (``World`` then compiles the spec).

Used by ``World`` for planar scenes of at least :data:`MIN_ROBOTS` robots without movable
objects (below that ``spec.compile()`` is as quick).
"""

from __future__ import annotations

import os
import re
import tempfile

import mujoco
import numpy as np

from swarm_mj.world.arena import build_spec
from swarm_mj.world.robot import add_robot, pose_fields
from swarm_mj.world.robot_specs import IR_RANGE_DEFAULT

#: Robots per compiled leaf: a multiple of 4 / gcd(3, 4) = 4 (the leaves' dofs start at
#: multiples of 4), and small (each leaf's own constants pass is O(LEAF^2)).
LEAF = 100
#: The fewest robots for which ``World`` uses :func:`compile_planar` (measured: equal at
#: ~1,000, 2.5x quicker at 4,000, 5x at 10,000).
MIN_ROBOTS = 2000

# per-robot fields that differ between the stand-in and the robot, by the kind of row
_ROWS = {
    "body": ("body_simple", "body_sameframe", "body_ipos", "body_invweight0"),
    "jnt": ("jnt_type", "jnt_axis"),
    "dof": ("dof_simplenum", "dof_invweight0", "dof_M0", "dof_length"),
    "actuator": ("actuator_acc0",),
}
# the sparse reduced inertia (and its maps): per leaf, and what its entries index (their
# offset in leaf g is that size summed over the leaves before it)
_SPARSE = {"M_rownnz": None, "M_rowadr": "nC", "M_colind": "nv", "mapM2M": "nM",
           "mapD2M": "nD", "mapM2D": "nC"}


def applies(cfg) -> bool:
    """Whether :func:`compile_planar` is meant for this ``WorldConfig``."""
    return (cfg.fidelity == "planar" and cfg.n_robots >= MIN_ROBOTS and not cfg.objects)


# -- the binary model's layout ------------------------------------------------------------
def _macros(path: str) -> dict[str, list[str]]:
    out, cur = {}, None
    with open(path) as f:
        for line in f:
            if cur is None:
                m = re.match(r"#define\s+(\w+)\b(.*)", line)
                if m and line.rstrip().endswith("\\"):
                    cur = m.group(1)
                    out[cur] = [m.group(2).rstrip().rstrip("\\")]
            else:
                out[cur].append(line.rstrip().rstrip("\\"))
                if not line.rstrip().endswith("\\"):
                    cur = None
    return out


def _expand(mac: dict, name: str) -> list[str]:
    res = []
    for line in mac[name]:
        s = line.strip()
        if not s or s.startswith(("/*", "//")):
            continue
        m = re.match(r"X(?:NV)?\s*\(\s*[\w ]+?\s*,\s*(\w+)\s*,\s*.+?\s*,\s*.+?\s*\)\s*$", s)
        if m is None:
            m = re.match(r"X\(\s*(\w+)\s*\)$", s)
        if m is not None:
            res.append(m.group(1))
        elif s in mac:
            res += _expand(mac, s)
        else:
            raise ValueError(f"mjxmacro.h, {name}: cannot read {s!r}")
    return res


_LAYOUT = None


def _layout() -> tuple[list[str], list[str]]:
    """(size fields, array fields) of ``mjModel`` in the binary model's order, read from
    the installed MuJoCo's ``mjxmacro.h``."""
    global _LAYOUT
    if _LAYOUT is None:
        path = os.path.join(os.path.dirname(mujoco.__file__), "include", "mujoco",
                            "mjxmacro.h")
        mac = _macros(path)
        _LAYOUT = (_expand(mac, "MJMODEL_SIZES"), _expand(mac, "MJMODEL_POINTERS"))
    return _LAYOUT


def _raw(m: mujoco.MjModel, name: str) -> bytes:
    v = getattr(m, name)
    return v if isinstance(v, bytes) else np.ascontiguousarray(v).tobytes()


_HEAD = 20  # 5 ints: ID, sizeof(mjtNum), number of sizes, a version, number of arrays


def model_bytes(m: mujoco.MjModel) -> bytes:
    """``mj_saveModel`` of ``m`` into memory."""
    buf = np.zeros(mujoco.mj_sizeModel(m), np.uint8)
    mujoco.mj_saveModel(m, None, buf)
    return buf.tobytes()


def _split(m: mujoco.MjModel) -> tuple[bytes, dict[str, bytes]] | None:
    """The binary model of ``m`` as (header up to the first array, {array: bytes}), or None
    if it is not laid out as assumed (sizes after 5 ints, then structs, then the arrays in
    order)."""
    sizes, ptrs = _layout()
    buf = model_bytes(m)
    arrays = {p: _raw(m, p) for p in ptrs}
    head = len(buf) - sum(len(a) for a in arrays.values())
    hdr = np.frombuffer(buf[:_HEAD], np.int32)
    if head < _HEAD + 8 * len(sizes) or hdr[2] != len(sizes) or hdr[4] != len(ptrs):
        return None
    got = np.frombuffer(buf[_HEAD:_HEAD + 8 * len(sizes)], np.int64)
    if any(int(v) != int(getattr(m, s)) for s, v in zip(sizes, got, strict=True)):
        return None
    off = head
    for p in ptrs:
        a = arrays[p]
        if buf[off:off + len(a)] != a:
            return None
        off += len(a)
    return buf[:head], arrays


def _nbuffer(lengths: list[int]) -> int:
    """``mjModel.nbuffer`` for arrays of these byte lengths, in order (each starts on 64
    bytes, + 63 of slack); checked against the stand-in's own before it is used."""
    if not lengths:
        return 63
    return 63 + sum(-(-n // 64) * 64 for n in lengths[:-1]) + lengths[-1]


# -- the model ----------------------------------------------------------------------------
class _Leaves:
    """The real robots of ``poses``, :data:`LEAF` at a time, compiled alone: one spec of
    ``LEAF`` robots, re-posed for each leaf (setting a pose is ~10x quicker than building
    the robots again; a spec of the size of the last leaf for it)."""

    def __init__(self, poses: np.ndarray):
        self.poses = poses
        self.specs = {}

    def _spec(self, k: int):
        if k not in self.specs:
            spec = mujoco.MjSpec()
            spec.compiler.degree = False
            for i in range(k):
                add_robot(spec, i, 0.0, 0.0, 0.0, "planar", IR_RANGE_DEFAULT,
                          visuals=False, sites=False)
            parts = [(spec.body(f"r{i}_robot"), spec.joint(f"r{i}_x"), spec.joint(f"r{i}_y"),
                      spec.joint(f"r{i}_yaw")) for i in range(k)]
            self.specs[k] = (spec, parts)
        return self.specs[k]

    def model(self, start: int, stop: int) -> mujoco.MjModel:
        """The compiled model of robots start..stop-1 alone, as ``robot.add_robot`` builds
        them at their poses."""
        spec, parts = self._spec(stop - start)
        for (b, jx, jy, jw), (x, y, yaw) in zip(parts, self.poses[start:stop].tolist(),
                                                strict=True):
            f = pose_fields(x, y, yaw)  # as robot.add_robot sets them
            b.pos, b.quat = f["pos"], f["quat"]
            jx.axis, jx.ref = f["x_axis"], f["x_ref"]
            jy.axis, jy.ref = f["y_axis"], f["y_ref"]
            jw.ref = f["yaw_ref"]
        return spec.compile()


def compile_planar(cfg, poses: np.ndarray) -> mujoco.MjModel | None:
    """The compiled physics model of ``arena.build_spec(cfg, poses, physics_only=True)``
    (planar, no movable objects), byte for byte, in O(N); None if a check fails."""
    n = len(poses)
    if cfg.fidelity != "planar" or cfg.objects or n == 0:
        return None
    fake = build_spec(cfg, poses, physics_only=True, simple=True).compile()
    body = np.array([mujoco.mj_name2id(fake, mujoco.mjtObj.mjOBJ_BODY, f"r{i}_robot")
                     for i in range(n)])
    # the structure assumed: the robots' trees are all there is, in order, 3 dofs each
    r3 = 3 * np.arange(n)
    if (fake.nv != 3 * n or fake.njnt != 3 * n or fake.nu != 3 * n or fake.ntree != n
            or not np.array_equal(body, body[0] + np.arange(n))
            or not np.array_equal(fake.body_jntadr[body], r3)
            or not np.array_equal(fake.body_dofadr[body], r3)
            or not np.array_equal(fake.actuator_trnid[:, 0], np.arange(3 * n))
            or np.any(fake.body_bvhnum[body] != 1) or fake.nbvh != fake.nbvhstatic):
        return None
    try:
        split = _split(fake)
    except (OSError, ValueError):  # no mjxmacro.h, or one it cannot read
        return None
    if split is None:
        return None
    head, arrays = split
    sizes, ptrs = _layout()
    if _nbuffer([len(arrays[p]) for p in ptrs]) != fake.nbuffer:
        return None
    fields = {name: getattr(fake, name).copy() for rows in _ROWS.values() for name in rows}
    fields["bvh_aabb"] = fake.bvh_aabb.copy()
    sparse = {name: [] for name in _SPARSE}
    before = {"nv": 0, "nM": 0, "nD": 0, "nC": 0}
    leaves = _Leaves(np.asarray(poses, dtype=float))
    for start in range(0, n, LEAF):
        stop = min(n, start + LEAF)
        leaf = leaves.model(start, stop)
        k = stop - start
        if leaf.nbody != k + 1 or leaf.nv != 3 * k or leaf.nu != 3 * k:
            return None
        rows = {"body": (body[start:stop], np.arange(1, k + 1)),
                "jnt": (np.arange(3 * start, 3 * stop), np.arange(3 * k)),
                "dof": (np.arange(3 * start, 3 * stop), np.arange(3 * k)),
                "actuator": (np.arange(3 * start, 3 * stop), np.arange(3 * k))}
        for kind, names in _ROWS.items():
            dst, src = rows[kind]
            for name in names:
                fields[name][dst] = getattr(leaf, name)[src]
        fields["bvh_aabb"][fake.body_bvhadr[body[start:stop]]] = \
            leaf.bvh_aabb[leaf.body_bvhadr[1:]]
        for name, size in _SPARSE.items():
            a = getattr(leaf, name).astype(np.int32)
            sparse[name].append(a + (before[size] if size else 0))
        for size in before:
            before[size] += int(getattr(leaf, size))
    if before["nM"] != fake.nM or before["nD"] != fake.nD:
        return None
    new = {**{k: v for k, v in fields.items()},
           **{k: np.concatenate(v) for k, v in sparse.items()}}
    for name, value in new.items():
        if value.dtype != getattr(fake, name).dtype:
            return None
        arrays[name] = np.ascontiguousarray(value).tobytes()
    new_sizes = {"nC": before["nC"], "nbuffer": _nbuffer([len(arrays[p]) for p in ptrs])}
    head = bytearray(head)
    for name, value in new_sizes.items():
        k = _HEAD + 8 * sizes.index(name)
        head[k:k + 8] = np.int64(value).tobytes()
    with tempfile.NamedTemporaryFile(suffix=".mjb", delete=False) as f:
        f.write(bytes(head))
        for p in ptrs:
            f.write(arrays[p])
    try:
        model = mujoco.MjModel.from_binary_path(f.name)
    except ValueError:  # MuJoCo refused the rewritten model
        return None
    finally:
        os.unlink(f.name)
    _set_global_constants(model, fields["dof_length"][r3 + 2], body)
    return model


def _set_global_constants(m: mujoco.MjModel, robot_size: np.ndarray, body: np.ndarray) -> None:
    """What ``mj_setConst`` computes from all bodies at once, as it computes it: the
    camera and light offsets from the subtree centre of mass (``set0``), the mean diagonal
    inertia and the mean body size (``setStat``). ``robot_size`` (N,): the robots' body
    sizes (their yaw dofs' ``dof_length``, which ``setStat`` sets to them)."""
    d = mujoco.MjData(m)
    d.qpos[:] = m.qpos0
    cam, light = m.cam_mode.copy(), m.light_mode.copy()
    m.cam_mode[:] = mujoco.mjtCamLight.mjCAMLIGHT_FIXED
    m.light_mode[:] = mujoco.mjtCamLight.mjCAMLIGHT_FIXED
    try:
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        mujoco.mj_camlight(m, d)
    finally:
        m.cam_mode[:], m.light_mode[:] = cam, light
    for i in range(m.ncam):
        j = m.cam_targetbodyid[i] if m.cam_targetbodyid[i] >= 0 else m.cam_bodyid[i]
        m.cam_poscom0[i] = d.cam_xpos[i] - d.subtree_com[j]
    for i in range(m.nlight):
        j = m.light_targetbodyid[i] if m.light_targetbodyid[i] >= 0 else m.light_bodyid[i]
        m.light_poscom0[i] = d.light_xpos[i] - d.subtree_com[j]
    mujoco.mj_makeM(m, d)
    total = 0.0
    for v in d.M[m.M_rowadr + m.M_rownnz - 1].tolist():  # in dof order, as setStat sums
        total += v
    m.stat.meaninertia = total / m.nv
    # body sizes: the robots' from their leaves; a static body's is its largest geom
    # bounding radius + distance from its centre of mass (it has no joints)
    size = np.zeros(m.nbody)
    size[body] = robot_size
    for i in np.setdiff1d(np.arange(1, m.nbody), body):
        for g in range(m.body_geomadr[i], m.body_geomadr[i] + m.body_geomnum[i]):
            if m.geom_rbound[g] > 0:
                dx, dy, dz = (d.xipos[i] - d.geom_xpos[g]).tolist()
                size[i] = max(size[i], m.geom_rbound[g] + float(np.sqrt(dx * dx + dy * dy
                                                                        + dz * dz)))
    total = 0.0
    for v in size[1:].tolist():
        total += max(v, 1e-5) / (m.nbody - 1)
    m.stat.meansize = total
