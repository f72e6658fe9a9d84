"""``World``: a compiled swarm scene driven by wheel speeds, read as poses and IR ranges."""

from __future__ import annotations

import time

import mujoco
import numpy as np

import swarm_mj.world.fast_compile as fast_compile
import swarm_mj.world.kernels as kernels
from swarm_mj.errors import RunError
from swarm_mj.world.arena import build_spec, place_robots
from swarm_mj.world.config import WorldConfig
from swarm_mj.world.ir_sites import ir_site_frames
from swarm_mj.world.object_specs import placement_config
from swarm_mj.world.objects import ObjectSet
from swarm_mj.world.robot_specs import (
    AXLE_TRACK,
    BODY_BIT,
    IR_ANGLES,
    MAX_WHEEL_SPEED,
    N_IR,
    ROBOT_RADIUS,
    WHEEL_RADIUS,
)


class World:
    """N PsiSwarm-like robots in an arena, in the fidelity chosen by ``cfg.fidelity``.

    Both fidelities take the same command, wheel angular speeds (N, 2) [left, right] in
    rad/s. ``planar`` turns them into (v, omega) and, every physics step, into world-frame
    velocity targets of the x/y/yaw joint actuators from the current yaw (no sideways slip);
    ``wheeled`` puts them on the wheel velocity actuators. Names are resolved to index arrays
    once, here.

    Attributes:
        cfg: the WorldConfig.
        model, data: ``mujoco.MjModel`` / ``mujoco.MjData``.
        initial_poses: (N, 3) x, y, yaw as placed.
        robot_radius, wheel_radius, axle_track, max_wheel_speed, ir_range: floats (SI).
        ir_angles: (8,) IR directions in the robot frame, rad (counter-clockwise from +x).
        build_seconds: wall seconds of the construction: ``build`` (placement and the
            ``MjSpec``), ``compile`` (``spec.compile()``; for the scenes of
            ``fast_compile.applies``, ``fast_compile.compile_planar`` with the specs it
            builds, and ``build`` is the placement), ``setup`` (``MjData``, name
            look-ups, the first ``mj_forward``). Informational (``swarm-mj bench``).
    """

    robot_radius = ROBOT_RADIUS
    wheel_radius = WHEEL_RADIUS
    axle_track = AXLE_TRACK
    max_wheel_speed = MAX_WHEEL_SPEED

    def __init__(self, cfg: WorldConfig, rng: np.random.Generator):
        self.cfg = cfg
        self.n = cfg.n_robots
        self.ir_range = float(cfg.ir_range)
        self.ir_angles = IR_ANGLES.copy()
        t0 = time.perf_counter()
        self.initial_poses = place_robots(placement_config(cfg), rng)
        t1 = time.perf_counter()
        # big planar scenes: the same model byte for byte, without MuJoCo's O(N^2)
        # constants pass (world/fast_compile.py); None where it does not apply
        model = (fast_compile.compile_planar(cfg, self.initial_poses)
                 if fast_compile.applies(cfg) else None)
        self.objects = None  # (fast_compile.applies: no objects)
        if model is None:
            spec = build_spec(cfg, self.initial_poses, physics_only=True)
            self.objects = ObjectSet.build(spec, cfg)  # None without objects
            t1 = time.perf_counter()
            model = spec.compile()
        self.model = model
        t2 = time.perf_counter()
        self.data = mujoco.MjData(self.model)
        self._visual = None  # (spec, model, data, sensor addresses), built on demand
        m = self.model
        if self.objects is not None:
            self.objects.bind(m)
        n = self.n

        def ids(kind, fmt, model=m):
            return np.array([mujoco.mj_name2id(model, kind, fmt.format(i)) for i in range(n)],
                            dtype=np.int64)

        self._ids = ids
        J, A = mujoco.mjtObj.mjOBJ_JOINT, mujoco.mjtObj.mjOBJ_ACTUATOR
        self._body = ids(mujoco.mjtObj.mjOBJ_BODY, "r{}_robot")
        self._shell = ids(mujoco.mjtObj.mjOBJ_GEOM, "r{}_shell")
        # IR sites are not in the physics model: posed from the body (ir_site_frames)
        self._site_pos, self._site_quat = ir_site_frames()
        assert not np.any(self._site_quat[:, 3]), "pose_sites needs horizontal site z axes"
        jx, jy, jw = ids(J, "r{}_x"), ids(J, "r{}_y"), ids(J, "r{}_yaw")
        self._q = np.ascontiguousarray(np.stack([m.jnt_qposadr[j] for j in (jx, jy, jw)],
                                                axis=1).reshape(n, 3), dtype=np.int64)
        self._v = np.stack([m.jnt_dofadr[j] for j in (jx, jy, jw)], axis=1).reshape(n, 3)
        if cfg.fidelity == "planar":
            self._act = np.ascontiguousarray(
                np.stack([ids(A, "r{}_vx"), ids(A, "r{}_vy"), ids(A, "r{}_wz")],
                         axis=1).reshape(n, 3), dtype=np.int64)
        else:
            self._vz = m.jnt_dofadr[ids(J, "r{}_z")] if n else np.zeros(0, dtype=int)
            self._act = np.stack([ids(A, "r{}_left"), ids(A, "r{}_right")],
                                 axis=1).reshape(n, 2)
        # Static obstacles (walls, boxes, cylinders) for the fast ray cast, in 2D.
        self._rects, self._circles = self._static_shapes()
        mujoco.mj_forward(m, self.data)
        self._warnings = self._warning_count()
        self.build_seconds = {"build": t1 - t0, "compile": t2 - t1,
                              "setup": time.perf_counter() - t2}

    # -- construction helpers -------------------------------------------------------------
    def _static_shapes(self):
        m = self.model
        rects, circles = [], []
        for g in range(m.ngeom):
            if m.body_weldid[m.geom_bodyid[g]] != 0 or m.geom_contype[g] != BODY_BIT:
                continue
            x, y = m.geom_pos[g, :2]
            if m.geom_type[g] == mujoco.mjtGeom.mjGEOM_BOX:
                hx, hy = m.geom_size[g, :2]
                rects.append((x - hx, y - hy, x + hx, y + hy))
            elif m.geom_type[g] == mujoco.mjtGeom.mjGEOM_CYLINDER:
                circles.append((x, y, m.geom_size[g, 0]))
        return np.array(rects, dtype=float).reshape(-1, 4), np.array(
            circles, dtype=float).reshape(-1, 3)

    def _warning_count(self) -> int:
        return int(self.data.warning.number.sum())

    # -- API ----------------------------------------------------------------------------
    @property
    def time(self) -> float:
        """Simulated time, s."""
        return float(self.data.time)

    def spec_xml(self) -> str:
        """The MJCF of the full model (:meth:`visual`) as a string (loads on its own in
        plain MuJoCo)."""
        return self._full()[0].to_xml()

    def _full(self):
        """(spec, model, data, sensor addresses (N, 8)) of the full model, built once."""
        if self._visual is None:
            spec = build_spec(self.cfg, self.initial_poses)
            ObjectSet.build(spec, self.cfg)  # the same joints, in the same order
            # Compiling runs mj_forward once; its rangefinders (every ray against every
            # geom, O(N^2)) would be half the compile time at N = 3000 and are not read.
            flags = spec.option.disableflags
            spec.option.disableflags = flags | mujoco.mjtDisableBit.mjDSBL_SENSOR
            try:
                model = spec.compile()
            finally:
                spec.option.disableflags = flags
            model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_SENSOR
            sens = np.stack([self._ids(mujoco.mjtObj.mjOBJ_SENSOR, f"r{{}}_ir{k}", model)
                             for k in range(N_IR)], axis=1).reshape(self.n, N_IR)
            adr = model.sensor_adr[sens] if self.n else np.zeros((0, N_IR), dtype=int)
            self._visual = (spec, model, mujoco.MjData(model), adr)
        return self._visual

    def visual(self) -> tuple[mujoco.MjModel, mujoco.MjData]:
        """The full model (visual-only geoms, IR sites, rangefinders, lights, cameras) and
        its data, posed at the current state (qpos, qvel, time copied from the physics
        model, which has the same joints in the same order; kinematics and cameras
        computed). Built on the first call; each call re-poses the same ``MjData``. For
        renderers and viewers: the physics model :attr:`model` lacks what only draws."""
        _, model, data, _ = self._full()
        data.qpos[:] = self.data.qpos
        data.qvel[:] = self.data.qvel
        data.time = self.data.time
        mujoco.mj_kinematics(model, data)
        mujoco.mj_camlight(model, data)
        return model, data

    def step(self, wheel_speeds) -> None:
        """Advance one control period with wheel speeds (N, 2) [left, right], rad/s.

        Speeds are clipped to +-max_wheel_speed. Raises ``RunError`` on a physics blow-up
        (non-finite qpos or a new MuJoCo warning)."""
        w = np.asarray(wheel_speeds, dtype=float)
        if w.shape != (self.n, 2):
            raise ValueError(f"wheel_speeds: shape {w.shape}, expected ({self.n}, 2)")
        m, d = self.model, self.data
        planar = self.cfg.fidelity == "planar"
        if planar:  # wheel speeds clipped, (v, omega), and each substep's velocity targets
            v = np.empty(self.n)
            kernels.planar_wheels(w, self.max_wheel_speed, self.wheel_radius,
                                  self.axle_track, self._act, v, d.ctrl)
            for _ in range(self.cfg.substeps):
                kernels.planar_ctrl(v, d.qpos, self._q, self._act, d.ctrl)
                mujoco.mj_step(m, d)
        else:
            d.ctrl[self._act[:, 0]] = w[:, 0]
            d.ctrl[self._act[:, 1]] = w[:, 1]
            mujoco.mj_step(m, d, self.cfg.substeps)
        self._check()
        mujoco.mj_kinematics(m, d)  # so site/geom poses match qpos for ir_ranges()

    def _check(self) -> None:
        d = self.data
        if not np.isfinite(d.qpos).all():
            bad = np.flatnonzero(~np.isfinite(d.qpos))[:5]
            raise RunError(f"physics blow-up at t={d.time:.4f}: non-finite qpos at {bad.tolist()}")
        count = self._warning_count()
        if count > self._warnings:
            names = [mujoco.mjtWarning(i).name for i, wn in enumerate(d.warning) if wn.number]
            self._warnings = count
            raise RunError(f"physics blow-up at t={d.time:.4f}: MuJoCo warnings {names}")

    def park(self, i: int) -> None:
        """Take robot ``i`` out of play: teleport it to its own spot in a row 10 m beyond the
        arena's right wall (0.5 m apart, so parked robots never touch), at rest. It keeps
        its collisions, so nothing else changes in the model."""
        x = self.cfg.arena_size[0] / 2 + 10.0 + 0.5 * int(i)
        q, v = self.data.qpos, self.data.qvel
        q[self._q[i, 0]], q[self._q[i, 1]] = x, 0.0
        v[self._v[i]] = 0.0
        if self.cfg.fidelity != "planar":
            v[self._vz[i]] = 0.0
        mujoco.mj_kinematics(self.model, self.data)

    def place(self, poses: np.ndarray) -> None:
        """Put every robot at ``poses`` (N, 3) x, y (m), yaw (rad), at rest: a constructed
        initial state (a test's arc, a user's formation) instead of the random placement."""
        poses = np.asarray(poses, dtype=float)
        if poses.shape != (self.n, 3):
            raise ValueError(f"poses of shape {poses.shape}, expected ({self.n}, 3)")
        q = self.data.qpos
        for k in range(3):
            q[self._q[:, k]] = poses[:, k]
        self.data.qvel[:] = 0.0
        mujoco.mj_forward(self.model, self.data)

    @property
    def poses(self) -> np.ndarray:
        """(N, 3) x, y (m), yaw (rad, in [-pi, pi))."""
        out = np.empty((self.n, 3))
        kernels.poses(self.data.qpos, self._q, out)
        return out

    @property
    def velocities(self) -> np.ndarray:
        """(N, 3) vx, vy (world frame, m/s), yaw rate (rad/s)."""
        return self.data.qvel[self._v]

    def kinetic_energy(self) -> float:
        """Planar kinetic energy of the robot bodies, summed (J): m v^2/2 + I_z w^2/2."""
        vel = self.velocities
        mass = self.model.body_mass[self._body]
        izz = self.model.body_inertia[self._body, 2]
        return float(0.5 * np.sum(mass * (vel[:, 0] ** 2 + vel[:, 1] ** 2) + izz * vel[:, 2] ** 2))

    def ir_ranges(self) -> np.ndarray:
        """(N, 8) IR readings, m; nothing seen = ir_range: the IR sites posed from the
        robot bodies and a culled analytic ray cast (``kernels.sense``), the readings of
        MuJoCo's rangefinders (:meth:`ir_ranges_mujoco`, the tests' oracle) to ~1e-12 m.
        Raises ``RunError`` where a robot's position is not finite."""
        d = self.data
        n, s = self.n, len(self._site_pos)
        org, dirs, r = np.empty((n, s, 2)), np.empty((n, s, 2)), np.empty((n, s))
        if not kernels.sense(d.xpos, d.xmat, d.xquat, self._body, d.geom_xpos, self._shell,
                             self._site_pos, self._site_quat, self.robot_radius,
                             self.ir_range, self.robot_radius + 1e-3, self._rects,
                             self._circles, org, dirs, r):
            raise RunError(f"IR at t={d.time:.4f}: a robot's position is not finite")
        if self.objects is not None:  # movable objects (world/objects.py)
            r = self.objects.see(d, org, dirs, r, self.ir_range)
        return r

    def ir_origins(self) -> tuple[np.ndarray, np.ndarray]:
        """(N, 8, 2) origins (m) and (N, 8, 2) unit directions (x, y) of the IR rays, world
        frame: the IR sites' ``site_xpos`` and the z axis of ``site_xmat``, posed
        here from the body pose with MuJoCo's own arithmetic (``kernels.pose_sites``: both
        robots turn about z only)."""
        d, n, s = self.data, self.n, len(self._site_pos)
        org, dirs = np.empty((n, s, 2)), np.empty((n, s, 2))
        kernels.pose_sites(d.xpos, d.xmat, d.xquat, self._body, self._site_pos,
                           self._site_quat, org, dirs)
        return org, dirs

    def ir_ranges_mujoco(self) -> np.ndarray:
        """MuJoCo's rangefinders of the full model (:meth:`visual`) posed at the current state,
        evaluated now (negative = nothing seen -> ir_range)."""
        m, d = self.visual()
        m.opt.disableflags &= ~int(mujoco.mjtDisableBit.mjDSBL_SENSOR)
        try:
            mujoco.mj_sensorPos(m, d)
        finally:
            m.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_SENSOR
        r = d.sensordata[self._full()[3]].copy()
        r[r < 0] = self.ir_range
        return np.minimum(r, self.ir_range)

