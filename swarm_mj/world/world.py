"""``World``: a compiled swarm scene driven by wheel speeds, read as poses and IR ranges."""

from __future__ import annotations

import mujoco
import numpy as np

from swarm_mj.errors import RunError
from swarm_mj.world import objects, raycast, robot
from swarm_mj.world.arena import build_spec, place_robots
from swarm_mj.world.config import WorldConfig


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
    """

    robot_radius = robot.ROBOT_RADIUS
    wheel_radius = robot.WHEEL_RADIUS
    axle_track = robot.AXLE_TRACK
    max_wheel_speed = robot.MAX_WHEEL_SPEED

    def __init__(self, cfg: WorldConfig, rng: np.random.Generator):
        self.cfg = cfg
        self.n = cfg.n_robots
        self.ir_range = float(cfg.ir_range)
        self.ir_angles = robot.IR_ANGLES.copy()
        self.initial_poses = place_robots(objects.placement_config(cfg), rng)
        self._spec = build_spec(cfg, self.initial_poses)
        self.objects = objects.ObjectSet.build(self._spec, cfg)  # None without objects
        # Compiling runs mj_forward once; its rangefinders (every ray against every geom,
        # O(N^2)) would be half the compile time at N = 3000 and are never read.
        flags = self._spec.option.disableflags
        self._spec.option.disableflags = flags | mujoco.mjtDisableBit.mjDSBL_SENSOR
        try:
            self.model = self._spec.compile()
        finally:
            self._spec.option.disableflags = flags
        self.data = mujoco.MjData(self.model)
        m = self.model
        if self.objects is not None:
            self.objects.bind(m)
        n = self.n

        def ids(kind, fmt):
            return np.array([mujoco.mj_name2id(m, kind, fmt.format(i)) for i in range(n)],
                            dtype=np.int64)

        J, A = mujoco.mjtObj.mjOBJ_JOINT, mujoco.mjtObj.mjOBJ_ACTUATOR
        self._body = ids(mujoco.mjtObj.mjOBJ_BODY, "r{}_robot")
        self._shell = ids(mujoco.mjtObj.mjOBJ_GEOM, "r{}_shell")
        self._site = np.stack([ids(mujoco.mjtObj.mjOBJ_SITE, f"r{{}}_ir{k}")
                               for k in range(robot.N_IR)], axis=1).reshape(n, robot.N_IR)
        sens = np.stack([ids(mujoco.mjtObj.mjOBJ_SENSOR, f"r{{}}_ir{k}")
                         for k in range(robot.N_IR)], axis=1).reshape(n, robot.N_IR)
        self._sensadr = m.sensor_adr[sens] if n else np.zeros((0, robot.N_IR), dtype=int)
        if cfg.fidelity == "planar":
            jx, jy, jw = ids(J, "r{}_x"), ids(J, "r{}_y"), ids(J, "r{}_yaw")
            self._q = np.stack([m.jnt_qposadr[j] for j in (jx, jy, jw)], axis=1).reshape(n, 3)
            self._v = np.stack([m.jnt_dofadr[j] for j in (jx, jy, jw)], axis=1).reshape(n, 3)
            self._act = np.stack([ids(A, "r{}_vx"), ids(A, "r{}_vy"), ids(A, "r{}_wz")],
                                 axis=1).reshape(n, 3)
        else:
            root = ids(J, "r{}_root")
            self._q0 = m.jnt_qposadr[root] if n else np.zeros(0, dtype=int)
            self._v0 = m.jnt_dofadr[root] if n else np.zeros(0, dtype=int)
            self._act = np.stack([ids(A, "r{}_left"), ids(A, "r{}_right")],
                                 axis=1).reshape(n, 2)
        # Static obstacles (walls, boxes, cylinders) for the fast ray cast, in 2D.
        self._rects, self._circles = self._static_shapes()
        # Rangefinders cost ~380 ms per call for 1000 robots: never computed while stepping;
        # ir_mode "mujoco" runs them on demand in ir_ranges().
        m.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_SENSOR
        mujoco.mj_forward(m, self.data)
        self._warnings = self._warning_count()

    # -- construction helpers -------------------------------------------------------------
    def _static_shapes(self):
        m = self.model
        rects, circles = [], []
        for g in range(m.ngeom):
            if m.body_weldid[m.geom_bodyid[g]] != 0 or m.geom_contype[g] != robot.BODY_BIT:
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
        return int(np.sum(self.data.warning.number))

    # -- API ----------------------------------------------------------------------------
    @property
    def time(self) -> float:
        """Simulated time, s."""
        return float(self.data.time)

    def spec_xml(self) -> str:
        """The generated MJCF as a string (loads on its own in plain MuJoCo)."""
        return self._spec.to_xml()

    def step(self, wheel_speeds) -> None:
        """Advance one control period with wheel speeds (N, 2) [left, right], rad/s.

        Speeds are clipped to +-max_wheel_speed. Raises ``RunError`` on a physics blow-up
        (non-finite qpos or a new MuJoCo warning)."""
        w = np.asarray(wheel_speeds, dtype=float)
        if w.shape != (self.n, 2):
            raise ValueError(f"wheel_speeds: shape {w.shape}, expected ({self.n}, 2)")
        w = np.clip(w, -self.max_wheel_speed, self.max_wheel_speed)
        m, d = self.model, self.data
        if self.cfg.fidelity == "planar":
            v = self.wheel_radius * (w[:, 0] + w[:, 1]) / 2
            om = self.wheel_radius * (w[:, 1] - w[:, 0]) / self.axle_track
            qyaw = self._q[:, 2]
            ax, ay = self._act[:, 0], self._act[:, 1]
            d.ctrl[self._act[:, 2]] = om
            for _ in range(self.cfg.substeps):
                yaw = d.qpos[qyaw]
                d.ctrl[ax] = v * np.cos(yaw)
                d.ctrl[ay] = v * np.sin(yaw)
                mujoco.mj_step(m, d)
        else:
            d.ctrl[self._act[:, 0]] = w[:, 0]
            d.ctrl[self._act[:, 1]] = w[:, 1]
            mujoco.mj_step(m, d, self.cfg.substeps)
        self._check()
        mujoco.mj_kinematics(m, d)  # so site/geom poses match qpos for ir_ranges()

    def _check(self) -> None:
        d = self.data
        if not np.all(np.isfinite(d.qpos)):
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
        if self.cfg.fidelity == "planar":
            q[self._q[i, 0]], q[self._q[i, 1]] = x, 0.0
            v[self._v[i]] = 0.0
        else:
            q[self._q0[i]], q[self._q0[i] + 1] = x, 0.0
            v[self._v0[i]:self._v0[i] + 6] = 0.0
        mujoco.mj_kinematics(self.model, self.data)

    @property
    def poses(self) -> np.ndarray:
        """(N, 3) x, y (m), yaw (rad, in [-pi, pi))."""
        q = self.data.qpos
        if self.cfg.fidelity == "planar":
            out = q[self._q].copy()
        else:
            a = self._q0
            w, x, y, z = (q[a + 3], q[a + 4], q[a + 5], q[a + 6])
            yaw = np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
            out = np.column_stack([q[a], q[a + 1], yaw])
        out[:, 2] = (out[:, 2] + np.pi) % (2 * np.pi) - np.pi
        return out

    @property
    def velocities(self) -> np.ndarray:
        """(N, 3) vx, vy (world frame, m/s), yaw rate (rad/s)."""
        v = self.data.qvel
        if self.cfg.fidelity == "planar":
            return v[self._v].copy()
        a = self._v0
        rz = self.data.xmat[self._body].reshape(-1, 3, 3)[:, 2, :]  # world z row of R
        wz = np.einsum("ni,ni->n", rz, np.column_stack([v[a + 3], v[a + 4], v[a + 5]]))
        return np.column_stack([v[a], v[a + 1], wz])

    def kinetic_energy(self) -> float:
        """Planar kinetic energy of the robot bodies, summed (J): m v^2/2 + I_z w^2/2."""
        vel = self.velocities
        mass = self.model.body_mass[self._body]
        izz = self.model.body_inertia[self._body, 2]
        return float(0.5 * np.sum(mass * (vel[:, 0] ** 2 + vel[:, 1] ** 2) + izz * vel[:, 2] ** 2))

    def ir_ranges(self) -> np.ndarray:
        """(N, 8) IR readings, m; nothing seen = ir_range. ``ir_mode`` picks the method."""
        if self.cfg.ir_mode == "mujoco":
            return self.ir_ranges_mujoco()
        return self.ir_ranges_fast()

    def ir_ranges_fast(self) -> np.ndarray:
        """The culled analytic ray cast (``raycast.cast``) on the current site poses."""
        d = self.data
        org = d.site_xpos[self._site][..., :2]
        mat = d.site_xmat[self._site]
        dirs = np.stack([mat[..., 2], mat[..., 5]], axis=-1)
        centres = d.geom_xpos[self._shell][:, :2]
        r = raycast.cast(org, dirs, centres, self.robot_radius, self.ir_range,
                         self._rects, self._circles, reach=self.robot_radius + 1e-3)
        if self.objects is not None:  # movable objects (world/objects.py)
            r = self.objects.see(d, org, dirs, r, self.ir_range)
        return r

    def ir_ranges_mujoco(self) -> np.ndarray:
        """MuJoCo's rangefinders, evaluated now (negative = nothing seen -> ir_range)."""
        m, d = self.model, self.data
        m.opt.disableflags &= ~int(mujoco.mjtDisableBit.mjDSBL_SENSOR)
        try:
            mujoco.mj_sensorPos(m, d)
        finally:
            m.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_SENSOR
        r = d.sensordata[self._sensadr].copy()
        r[r < 0] = self.ir_range
        return np.minimum(r, self.ir_range)
