"""The IR sites of the robots, posed from their bodies with MuJoCo's own arithmetic.

The physics model that ``World`` steps has no IR sites (``arena.physics_parts``): the site
frames in the body frame are read once from a compiled robot (:func:`ir_site_frames`), and
each tick's world poses are computed from the bodies' poses as ``mj_kinematics`` computes
them (:func:`pose_sites`, and its form for bodies turned about z only,
:func:`pose_sites_z`), bit for bit (tests/world/test_physics_model.py).
"""

from __future__ import annotations

import mujoco
import numpy as np

from swarm_mj.world.robot import add_robot
from swarm_mj.world.robot_specs import IR_RANGE_DEFAULT, N_IR


def ir_site_frames() -> tuple[np.ndarray, np.ndarray]:
    """(8, 3) positions and (8, 4) unit quaternions of the IR sites in the body frame, as
    MuJoCo compiles them (the same for every robot). Cached."""
    global _SITE_FRAMES
    if _SITE_FRAMES is None:
        spec = mujoco.MjSpec()
        spec.compiler.degree = False
        add_robot(spec, 0, 0.0, 0.0, 0.0, "planar", IR_RANGE_DEFAULT)
        m = spec.compile()
        ids = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, f"r0_ir{k}")
               for k in range(N_IR)]
        _SITE_FRAMES = (m.site_pos[ids].copy(), m.site_quat[ids].copy())
    return _SITE_FRAMES


_SITE_FRAMES = None


def pose_sites(xpos, xmat, xquat, site_pos, site_quat) -> tuple[np.ndarray, np.ndarray]:
    """World (x, y) of sites fixed on bodies, as ``mj_kinematics`` computes them.

    xpos (N, 3), xmat (N, 9), xquat (N, 4): the bodies' poses; site_pos (K, 3), site_quat
    (K, 4): the sites in the body frame. Returns (N, K, 2) positions (``site_xpos[..., :2]``)
    and (N, K, 2) x, y of the site z axes (``site_xmat[..., [2, 5]]``), with the operations
    of MuJoCo's ``mj_local2Global`` in its order (``mju_mulMatVec3`` + ``mju_addTo3``;
    ``mju_mulQuat``, ``mju_quat2Mat``), so the same bits for bodies rotated about z only
    (planar robots; tests/world/test_physics_model.py checks it against MuJoCo)."""
    m = xmat[:, None, :]
    p = xpos[:, None, :]
    v0, v1, v2 = site_pos[:, 0], site_pos[:, 1], site_pos[:, 2]
    x = m[..., 0] * v0 + m[..., 1] * v1 + m[..., 2] * v2 + p[..., 0]
    y = m[..., 3] * v0 + m[..., 4] * v1 + m[..., 5] * v2 + p[..., 1]
    a = xquat[:, None, :]
    a0, a1, a2, a3 = a[..., 0], a[..., 1], a[..., 2], a[..., 3]
    b0, b1, b2, b3 = site_quat[:, 0], site_quat[:, 1], site_quat[:, 2], site_quat[:, 3]
    q0 = a0 * b0 - a1 * b1 - a2 * b2 - a3 * b3
    q1 = a0 * b1 + a1 * b0 + a2 * b3 - a3 * b2
    q2 = a0 * b2 - a1 * b3 + a2 * b0 + a3 * b1
    q3 = a0 * b3 + a1 * b2 - a2 * b1 + a3 * b0
    zx = 2 * (q1 * q3 + q0 * q2)
    zy = 2 * (q2 * q3 - q0 * q1)
    return np.stack([x, y], axis=-1), np.stack([zx, zy], axis=-1)


def pose_sites_z(xpos, xmat, xquat, site_pos, site_quat) -> tuple[np.ndarray, np.ndarray]:
    """:func:`pose_sites` for bodies rotated about z only and sites whose quaternion has no
    z component (``site_quat[:, 3] == 0``: horizontal z axes, as the IR sites): the same
    values with the terms that are exact zeros left out (``xquat[:, 1:3]``, ``xmat[:, [2,
    5]]`` and ``site_quat[:, 3]``; adding or subtracting an exact zero changes no bit of a
    non-zero float, and a zero result may differ only in its sign, which the ray cast treats
    alike). Half the numpy passes of :func:`pose_sites`; tests/world/test_physics_model.py
    checks the two equal."""
    p0, p1 = xpos[:, 0:1], xpos[:, 1:2]
    m0, m1, m3, m4 = xmat[:, 0:1], xmat[:, 1:2], xmat[:, 3:4], xmat[:, 4:5]
    a0, a3 = xquat[:, 0:1], xquat[:, 3:4]
    v0, v1 = site_pos[:, 0], site_pos[:, 1]
    b0, b1, b2 = site_quat[:, 0], site_quat[:, 1], site_quat[:, 2]
    out = np.empty((len(xpos), len(site_pos), 2))
    dirs = np.empty((len(xpos), len(site_pos), 2))
    np.add(m0 * v0 + m1 * v1, p0, out=out[..., 0])
    np.add(m3 * v0 + m4 * v1, p1, out=out[..., 1])
    q0 = a0 * b0
    q1 = a0 * b1 - a3 * b2
    q2 = a0 * b2 + a3 * b1
    q3 = a3 * b0
    np.multiply(2, q1 * q3 + q0 * q2, out=dirs[..., 0])
    np.multiply(2, q2 * q3 - q0 * q1, out=dirs[..., 1])
    return out, dirs
