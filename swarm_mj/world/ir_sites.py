"""The IR sites of the robots, posed from their bodies with MuJoCo's own arithmetic.

The physics model that ``World`` steps has no IR sites (``arena.physics_parts``): the site
frames in the body frame are read once from a compiled robot (:func:`ir_site_frames`), and
each tick's world poses are computed from the bodies' poses as ``mj_kinematics`` computes
them (``swarm_mj.world.kernels.pose_sites``), bit for bit (tests/world/test_physics_model.py).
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
