"""``Video3DObserver``: an mp4 rendered by MuJoCo from the model's "top" camera.

The scene is MuJoCo's own (robots, wheels, walls as modelled); on top of it each tick adds
decorative geoms to ``renderer.scene`` after ``update_scene``: a flat disc above every robot
in its state colour, and a capsule per link in its port colour. Decorations are not part of
the model, so they do not touch the physics.

Headless: ``MUJOCO_GL=egl`` (software Mesa works, slowly) or ``osmesa``, chosen by
:mod:`swarm_mj.observe.headless` before MuJoCo is imported.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from swarm_mj.errors import RunError
from swarm_mj.observe import colors
from swarm_mj.observe._video import FrameClock, open_mp4, write_frames
from swarm_mj.observe.base import Frame, SceneInfo
from swarm_mj.observe.draw2d import even_size
from swarm_mj.observe.headless import ensure_headless_gl

CAMERA = "top"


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


class Video3DObserver:
    """Writes an h264 mp4 of MuJoCo renders, one frame per ``1 / fps`` s of sim time.

    Args:
        path: the .mp4 to write.
        fps: frames per second of sim time.
        size: (width, height) in pixels, rounded down to even numbers; the model's offscreen
            buffer (``visual.global.offwidth/offheight``) must be at least this big.
        marker_height: z (m) of the state discs and link capsules; default 3 robot radii.
        camera: the camera to render from.
        shadows: render shadows and reflections; None (default) = only on a hardware GL
            (software Mesa renders about twice as fast without them).
    """

    def __init__(
        self,
        path: str | Path,
        fps: float = 10.0,
        size: tuple[int, int] = (640, 480),
        marker_height: float | None = None,
        camera: str = CAMERA,
        shadows: bool | None = None,
    ):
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

        model = world.model
        if mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, self.camera) < 0:
            raise RunError(f"--video-3d: the model has no camera named {self.camera!r}")
        self.scene = scene
        self._world = world
        self._mujoco = mujoco
        z = self.marker_height
        self._z = 3.0 * scene.robot_radius if z is None else float(z)
        max_geom = model.ngeom + 4 * scene.n_robots + 1000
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

    def _decorate(self, frame: Frame) -> None:
        mj = self._mujoco
        scn = self._renderer.scene
        r = self.scene.robot_radius
        poses = np.asarray(frame.poses, dtype=np.float64).reshape(-1, 3)
        state_rgba = np.ones((len(poses), 4), dtype=np.float32)
        state_rgba[:, :3] = colors.state_rgb(frame.robot_state, colors.STATE_RGB_LIT) / 255.0
        z = self._z
        size = np.array([0.7 * r, 0.002, 0.0])
        for i in range(len(poses)):
            if scn.ngeom >= scn.maxgeom:
                return
            g = scn.geoms[scn.ngeom]
            pos = np.array([poses[i, 0], poses[i, 1], z])
            mj.mjv_initGeom(g, mj.mjtGeom.mjGEOM_CYLINDER, size, pos, self._eye, state_rgba[i])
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
            mj.mjv_initGeom(g, mj.mjtGeom.mjGEOM_CAPSULE, np.zeros(3), np.zeros(3), self._eye, rgba)
            a = np.array([poses[parent, 0], poses[parent, 1], z + 0.003])
            b = np.array([poses[child, 0], poses[child, 1], z + 0.003])
            mj.mjv_connector(g, mj.mjtGeom.mjGEOM_CAPSULE, width, a, b)
            _matte(g)
            scn.ngeom += 1

    def record(self, frame: Frame) -> None:
        due = self._clock.frames_due(frame.sim_time)
        if not due:
            return
        self._renderer.update_scene(self._world.data, camera=self.camera)
        self._decorate(frame)
        img = self._renderer.render()
        write_frames(self._writer, img, due)
        self.frames_written += due

    def close(self, summary: dict) -> None:
        if self._writer is not None:
            if self.frames_written == 0:
                self._renderer.update_scene(self._world.data, camera=self.camera)
                self._writer.append_data(self._renderer.render())
                self.frames_written = 1
            self._writer.close()
            self._writer = None
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
