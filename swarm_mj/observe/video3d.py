"""``Video3DObserver``: an mp4 rendered by MuJoCo, looking straight down on the flock.

The scene is MuJoCo's own (robots, wheels, walls as modelled), seen by a free camera above
the view box (the flock's bounding box, gliding from frame to frame, or the whole arena;
or a camera of the model, e.g. "top"). On top of it each tick adds decorative geoms to
``renderer.scene`` after ``update_scene``: a flat disc on every robot's top in its state
colour, a capsule per link in its port colour at the robots' top height (so that, seen in
perspective, a link lies on the two robots it joins), and a floor-coloured slab under the
floor that fills the view to the edges (no black border). The scene's lights are dimmed
(``LIGHT_SCALE``) so the floor and the robots' tops keep their colours instead of
saturating to white. Decorations and lights are not part of the model, so they do not touch
the physics.

Headless: ``MUJOCO_GL=egl`` (software Mesa works, slowly) or ``osmesa``, chosen by
:mod:`swarm_mj.observe.headless` before MuJoCo is imported.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

import swarm_mj.observe.colors as colors
import swarm_mj.observe.framing as framing_mod
from swarm_mj.errors import RunError
from swarm_mj.observe._video import FrameClock, open_mp4, write_frames
from swarm_mj.observe.base import Frame, SceneInfo
from swarm_mj.observe.headless import ensure_headless_gl
from swarm_mj.observe.raster import even_size

CAMERA = "top"
#: Factor on the diffuse light of every light of the scene (the arena's sun plus MuJoCo's
#: headlight add up to more than 1: a light floor renders white).
LIGHT_SCALE = 0.6
FLOOR_RGBA = (0.82, 0.82, 0.8, 1.0)  # the arena builder's floor colour


def software_gl(renderer) -> bool:
    """Whether ``renderer``'s OpenGL is a software rasteriser (Mesa llvmpipe / softpipe)."""
    try:
        renderer._gl_context.make_current()
        from OpenGL import GL

        name = GL.glGetString(GL.GL_RENDERER) or b""
    except Exception:  # unknown: assume hardware
        return False
    name = name.decode(errors="replace").lower()
    return any(s in name for s in ("llvmpipe", "softpipe", "swrast", "software"))


def _matte(g) -> None:
    """No highlights, a little self-light: the colour code stays readable under any lights."""
    g.specular = 0.0
    g.shininess = 0.0
    g.emission = 0.0
    g.category = 4  # mjCAT_DECOR


def robot_top_z() -> float:
    """z (m) just above a robot's top: the white top disc ends 2 mm above the shell, the
    heading box 3.5 mm; a state disc here leaves the heading box's tip visible."""
    from swarm_mj.world.robot_specs import SHELL_Z

    return SHELL_Z[1] + 0.0025


def decorate_scene(scn, frame: Frame, robot_radius: float, z: float | None = None) -> None:
    """Append to the ``mujoco.MjvScene`` ``scn``: a flat disc in its state colour on each
    robot's top, and a capsule per link in its port colour at height ``z`` (m; default
    :func:`robot_top_z`). Stops quietly when ``scn.maxgeom`` is reached."""
    import mujoco as mj

    z = robot_top_z() if z is None else float(z)
    eye = np.eye(3).ravel()
    r = robot_radius
    poses = np.asarray(frame.poses, dtype=np.float64).reshape(-1, 3)
    state_rgba = np.ones((len(poses), 4), dtype=np.float32)
    state_rgba[:, :3] = colors.state_rgb(frame.robot_state, colors.STATE_RGB_LIT) / 255.0
    size = np.array([0.93 * r, 0.0005, 0.0])  # covers the robot's white top disc
    for i in range(len(poses)):
        if scn.ngeom >= scn.maxgeom:
            return
        g = scn.geoms[scn.ngeom]
        pos = np.array([poses[i, 0], poses[i, 1], z])
        mj.mjv_initGeom(g, mj.mjtGeom.mjGEOM_CYLINDER, size, pos, eye, state_rgba[i])
        _matte(g)
        scn.ngeom += 1
    links = np.asarray(frame.links, dtype=np.int64).reshape(-1, 3)
    width = 0.25 * r
    for parent, child, port in links:
        if scn.ngeom >= scn.maxgeom:
            return
        g = scn.geoms[scn.ngeom]
        rgba = np.ones(4, dtype=np.float32)
        rgba[:3] = colors.port_rgb(port) / 255.0
        mj.mjv_initGeom(g, mj.mjtGeom.mjGEOM_CAPSULE, np.zeros(3), np.zeros(3), eye, rgba)
        a = np.array([poses[parent, 0], poses[parent, 1], z + 0.001])
        b = np.array([poses[child, 0], poses[child, 1], z + 0.001])
        mj.mjv_connector(g, mj.mjtGeom.mjGEOM_CAPSULE, width, a, b)
        _matte(g)
        scn.ngeom += 1


class Video3DObserver:
    """Writes an h264 mp4 of MuJoCo renders, one frame per ``1 / fps`` s of sim time.

    Args:
        path: the .mp4 to write.
        fps: frames per second of sim time.
        size: (width, height) in pixels, rounded down to even numbers; the model's offscreen
            buffer (``visual.global.offwidth/offheight``) must be at least this big.
        marker_height: z (m) of the state discs and link capsules; default the robots' top
            (``swarm_mj.world.robot_specs.SHELL_Z``).
        camera: a camera of the model to render from (e.g. "top"); None (default) = a free
            camera straight above the view box given by ``framing``.
        framing: "flock" (follow the flock) or "arena" (the whole arena), with camera None.
        shadows: render shadows and reflections; None (default) = only on a hardware GL
            (software Mesa renders about twice as fast without them).
    """

    def __init__(
        self,
        path: str | Path,
        fps: float = 10.0,
        size: tuple[int, int] = (640, 480),
        marker_height: float | None = None,
        camera: str | None = None,
        shadows: bool | None = None,
        framing: str = "flock",
    ):
        if framing not in framing_mod.FRAMINGS:
            raise ValueError(f"framing {framing!r}: expected one of "
                             f"{', '.join(framing_mod.FRAMINGS)}")
        self.framing = framing
        self._follower = framing_mod.ViewFollower()
        self.path = Path(path)
        self.fps = float(fps)
        self.width, self.height = even_size(size)
        self.marker_height = marker_height
        self.camera = camera
        self.shadows = shadows
        self._clock = FrameClock(self.fps)
        self._renderer = None
        self._writer = None
        self.frames_written = 0

    def start(self, scene: SceneInfo) -> None:
        world = scene.world
        if world is None or getattr(world, "model", None) is None:
            raise RunError("--video-3d needs the MuJoCo world; this run has none")
        ensure_headless_gl()
        import mujoco

        model, _ = world.visual()  # the full model: the physics model lacks what only draws
        if self.camera is not None and mujoco.mj_name2id(
            model, mujoco.mjtObj.mjOBJ_CAMERA, self.camera
        ) < 0:
            raise RunError(f"--video-3d: the model has no camera named {self.camera!r}")
        self.scene = scene
        self._world = world
        self._mujoco = mujoco
        self._z = robot_top_z() if self.marker_height is None else float(self.marker_height)
        self._cam = mujoco.MjvCamera()
        self._cam.type = mujoco.mjtCamera.mjCAMERA_FREE
        self._cam.elevation = -90.0
        self._cam.azimuth = 90.0  # +x to the right, +y up, as in the 2D pictures
        self._fovy = float(model.vis.global_.fovy)
        max_geom = model.ngeom + 4 * scene.n_robots + 1001
        try:
            self._renderer = mujoco.Renderer(model, self.height, self.width, max_geom=max_geom)
        except Exception as err:  # no GL backend, or a framebuffer too small
            raise RunError(
                f"--video-3d: cannot render offscreen ({type(err).__name__}: {err}); "
                "run scripts/install-render-deps.sh, or set MUJOCO_GL=egl|osmesa before "
                "starting (and offwidth/offheight in the model >= the video size)"
            ) from err
        if self.shadows is None:
            self.shadows = not software_gl(self._renderer)
        if not self.shadows:
            for flag in (mujoco.mjtRndFlag.mjRND_SHADOW, mujoco.mjtRndFlag.mjRND_REFLECTION):
                self._renderer.scene.flags[flag] = False
        self._writer = open_mp4(self.path, self.fps)
        self._eye = np.eye(3).ravel()

    def _view_box(self, frame: Frame | None) -> np.ndarray:
        aspect = self.width / self.height
        sc = self.scene
        if self.framing == "arena" or frame is None or len(frame.poses) == 0:
            box = framing_mod.arena_box(sc.arena_size, sc.robot_radius)
        else:
            xy = np.asarray(frame.poses, dtype=np.float64).reshape(-1, 3)[:, :2]
            box = self._follower.update(
                framing_mod.fit_aspect(framing_mod.flock_box(xy, sc.robot_radius), aspect)
            )
        return framing_mod.fit_aspect(box, aspect)

    def _update_scene(self, frame: Frame | None) -> None:
        """The model's scene from the camera, the lights dimmed, the floor slab added."""
        mj = self._mujoco
        if self.camera is not None:
            self._renderer.update_scene(self._world.visual()[1], camera=self.camera)
            box = framing_mod.arena_box(self.scene.arena_size, self.scene.robot_radius)
        else:
            box = self._view_box(frame)
            cam = self._cam
            cam.lookat[:] = ((box[0] + box[1]) / 2, (box[2] + box[3]) / 2, 0.0)
            half_h = (box[3] - box[2]) / 2
            cam.distance = half_h / np.tan(np.radians(self._fovy) / 2) + self._z
            self._renderer.update_scene(self._world.visual()[1], camera=cam)
        scn = self._renderer.scene
        for k in range(scn.nlight):
            scn.lights[k].diffuse[:] = np.asarray(scn.lights[k].diffuse) * LIGHT_SCALE
            scn.lights[k].specular[:] = np.asarray(scn.lights[k].specular) * 0.3
        if scn.ngeom < scn.maxgeom:  # the floor's colour out to the edges of the view
            g = scn.geoms[scn.ngeom]
            cx, cy = (box[0] + box[1]) / 2, (box[2] + box[3]) / 2
            size = np.array([2.0 * (box[1] - box[0]), 2.0 * (box[3] - box[2]), 0.0005])
            mj.mjv_initGeom(g, mj.mjtGeom.mjGEOM_BOX, size, np.array([cx, cy, -0.002]),
                            self._eye, np.array(FLOOR_RGBA, dtype=np.float32))
            _matte(g)
            scn.ngeom += 1

    def _decorate(self, frame: Frame) -> None:
        decorate_scene(self._renderer.scene, frame, self.scene.robot_radius, self._z)

    def record(self, frame: Frame) -> None:
        due = self._clock.frames_due(frame.sim_time)
        if not due:
            return
        self._update_scene(frame)
        self._decorate(frame)
        img = self._renderer.render()
        write_frames(self._writer, img, due)
        self.frames_written += due

    def close(self, summary: dict) -> None:
        if self._writer is not None:
            if self.frames_written == 0:
                self._update_scene(None)
                self._writer.append_data(self._renderer.render())
                self.frames_written = 1
            self._writer.close()
            self._writer = None
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
