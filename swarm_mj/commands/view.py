"""``swarm-mj view RUN_DIR | RECORDING.rrd | EXPERIMENT.toml``: open it in the right viewer.

- a run folder (its ``recording.rrd``, from ``swarm-mj run --rerun save``) or an ``.rrd``
  file: rerun's native viewer (the ``rerun`` binary of rerun-sdk);
- an experiment file: MuJoCo's interactive viewer on the experiment's scene, the trial
  running live (``--seed``, ``--set``, ``--fidelity`` as for ``swarm-mj run``), with the
  robots' states and the links drawn on the robots.

Before starting a viewer it checks what the viewer needs and, when something is missing,
says so in one line naming the packages to install (exit 1): a display (``DISPLAY`` or
``WAYLAND_DISPLAY``; a machine without one can use ``xvfb-run`` or rerun's web viewer),
and for rerun a Vulkan driver (``mesa-vulkan-drivers`` gives a software one on a machine
without a GPU; without it rerun falls back to GL and exits). ``--print`` prints the
viewer command instead of starting it.
"""

from __future__ import annotations

import argparse
import os
import platform
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from swarm_mj.errors import RunError, UserError

#: Where the Vulkan loader looks for installable client drivers (Linux).
VULKAN_ICD_DIRS = ("/usr/share/vulkan/icd.d", "/etc/vulkan/icd.d", "/usr/local/share/vulkan/icd.d")

NO_DISPLAY = (
    "no display (DISPLAY and WAYLAND_DISPLAY are unset): run it on a desktop session, or "
    "under a virtual X server (apt-get install xvfb; xvfb-run -s '-screen 0 1600x1000x24 "
    "-extension Composite' swarm-mj view ...)"
)
NO_VULKAN = (
    "rerun's viewer needs a Vulkan driver and none is installed (no {dirs}): on a machine "
    "without a GPU apt-get install mesa-vulkan-drivers (software Vulkan); or open the "
    "recording in rerun's web viewer: rerun --web-viewer --bind 127.0.0.1 FILE.rrd"
)
#: What rerun's log says when it fails for a known reason (a regular expression, searched
#: line by line in the lines that :data:`ROUTINE` does not match) -> the advice.
RERUN_FAILED = {
    r"R32Float": "rerun fell back to OpenGL, which cannot draw its views: apt-get install "
                 "mesa-vulkan-drivers",
    r"(?i)\bx?composite\b": "rerun's window failed on the X server's Composite extension: "
                            "start Xvfb with -extension Composite (which turns it off)",
}
#: Lines rerun prints on every start, whether it then fails or not: wgpu's notice that the
#: surface's ``CompositeAlphaMode`` falls back to another. They say nothing about the cause.
ROUTINE = re.compile(r"CompositeAlphaMode|alpha mode", re.IGNORECASE)


def rerun_failure(returncode: int, log: str) -> str:
    """The one-line message for a rerun that exited with ``returncode`` and wrote ``log``:
    the advice of the first :data:`RERUN_FAILED` pattern found in a line that is not
    routine, else the log's last such line."""
    lines = [ln.strip() for ln in log.splitlines() if ln.strip() and not ROUTINE.search(ln)]
    for pattern, advice in RERUN_FAILED.items():
        if any(re.search(pattern, ln) for ln in lines):
            return f"rerun exited with code {returncode}: {advice}"
    last = lines[-1] if lines else "(no message)"
    return f"rerun exited with code {returncode}: {last[-300:]}"


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("view", help="open a run's recording in rerun, or an experiment's "
                       "scene in MuJoCo's viewer", description=__doc__.splitlines()[0])
    p.add_argument("target", help="a run folder, a .rrd recording, or an experiment .toml")
    p.add_argument("--seed", type=int, default=0, help="experiment: trial seed (default 0)")
    p.add_argument("--fidelity", choices=("planar", "wheeled"),
                   help="experiment: robot model (overrides world.fidelity)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="experiment: override a config key, as for swarm-mj run; repeatable")
    p.add_argument("--print", dest="print_only", action="store_true",
                   help="print what would be opened, and how, without opening it")
    p.set_defaults(func=main)


# ------------------------------------------------------------------ what to open
def recording_of(target: Path) -> Path:
    """The .rrd a run folder or a path names; UserError when there is none."""
    if target.is_dir():
        rrd = target / "recording.rrd"
        if rrd.is_file():
            return rrd
        others = sorted(target.glob("*.rrd"))
        if len(others) == 1:
            return others[0]
        found = f"{len(others)} .rrd files" if others else "no recording.rrd"
        raise UserError(str(target), "", found,
                        "a run folder made with 'swarm-mj run --rerun save' (or name the .rrd)")
    return target


def kind_of(target: Path) -> str:
    """"rerun" or "mujoco"; UserError for anything else."""
    if not target.exists():
        raise UserError("view", "", repr(str(target)), "an existing run folder, .rrd or .toml")
    if target.is_dir() or target.suffix == ".rrd":
        return "rerun"
    if target.suffix == ".toml":
        return "mujoco"
    raise UserError("view", "", repr(str(target)), "a run folder, a .rrd file or a .toml file")


# ------------------------------------------------------------------ what is missing
def has_display(env=None) -> bool:
    env = os.environ if env is None else env
    if platform.system() != "Linux":
        return True  # macOS, Windows: the window system is always there
    return bool(env.get("DISPLAY") or env.get("WAYLAND_DISPLAY"))


def has_vulkan_driver(dirs=None) -> bool:
    if platform.system() != "Linux":
        return True
    if os.environ.get("VK_ICD_FILENAMES") or os.environ.get("VK_DRIVER_FILES"):
        return True
    return any(Path(d).is_dir() and any(Path(d).glob("*.json"))
               for d in (VULKAN_ICD_DIRS if dirs is None else dirs))


def rerun_command(rrd: Path) -> list[str]:
    """The viewer command line for ``rrd`` (the ``rerun`` binary next to this Python, or
    on PATH)."""
    here = Path(sys.executable).with_name("rerun")
    exe = str(here) if here.is_file() else shutil.which("rerun")
    if exe is None:
        raise RunError("the rerun viewer is not installed: pip install rerun-sdk "
                       "(it ships the 'rerun' binary)")
    return [exe, str(rrd)]


def check_rerun_can_start() -> None:
    if not has_display():
        raise RunError(NO_DISPLAY)
    if not has_vulkan_driver():
        raise RunError(NO_VULKAN.format(dirs=", ".join(VULKAN_ICD_DIRS)))


def check_mujoco_can_start() -> None:
    if not has_display():
        raise RunError(NO_DISPLAY)
    gl = os.environ.get("MUJOCO_GL", "")
    if gl and gl != "glfw":
        raise RunError(f"MUJOCO_GL={gl} is an offscreen backend and MuJoCo's viewer needs a "
                       "window: unset MUJOCO_GL (or set it to glfw)")


# ------------------------------------------------------------------ opening
def open_rerun(rrd: Path) -> int:
    cmd = rerun_command(rrd)
    check_rerun_can_start()
    with tempfile.TemporaryFile(mode="w+") as log:
        res = subprocess.run(cmd, stderr=log)
        if res.returncode == 0:
            return 0
        log.seek(0)
        text = log.read()
    raise RunError(rerun_failure(res.returncode, text))


#: The viewer window's width / height assumed when framing (GLFW opens it at 2/3 of the
#: screen's size, so at the screen's aspect; 16:10 and 16:9 screens are both wider).
VIEW_ASPECT = 1.5
VIEW_MARGIN = 1.1  # the arena fills 1 / VIEW_MARGIN of the window's height or width


def arena_camera(arena_size, fovy_deg: float, aspect: float = VIEW_ASPECT):
    """MuJoCo viewer camera ``(lookat (3,) m, distance m, elevation deg, azimuth deg)``
    that frames an arena of ``arena_size`` (width, height) m centred on the origin, seen
    from above (elevation -85 degrees, +y up the window) by a camera of vertical field of
    view ``fovy_deg`` in a window ``aspect`` times as wide as high."""
    import math

    w, h = (float(v) for v in arena_size)
    half = max(h / 2.0, w / 2.0 / aspect) * VIEW_MARGIN  # what the height must show, m
    distance = half / math.tan(math.radians(fovy_deg) / 2.0)
    return (0.0, 0.0, 0.0), distance, -85.0, 90.0


def open_mujoco(args: argparse.Namespace) -> int:
    """The experiment's trial, running live in MuJoCo's passive viewer (about real time),
    with the state discs and links added to the viewer's user scene each tick."""
    from swarm_mj.config import load_experiment
    from swarm_mj.seeding import check_seed

    seed = check_seed(args.seed)
    overrides = list(args.overrides)
    if args.fidelity:
        overrides.append(f"world.fidelity={args.fidelity}")
    cfg = load_experiment(args.target, overrides)
    check_mujoco_can_start()
    import mujoco.viewer

    from swarm_mj.observe.video3d import LIGHT_SCALE, decorate_scene
    from swarm_mj.sim import Trial

    trial = Trial(cfg, seed)
    scene = trial.scene_info()
    period = float(scene.control_period)
    # the trial's full model (visual geoms; the physics model lacks them), posed each frame;
    # its own copy: its lights only change the picture
    model, data = trial.world.visual()
    model.light_diffuse[:] = model.light_diffuse * LIGHT_SCALE  # the floor stays grey,
    model.vis.headlight.diffuse[:] = model.vis.headlight.diffuse * LIGHT_SCALE  # not white
    try:  # without the side panels: the window is the arena's
        viewer = mujoco.viewer.launch_passive(model, data, show_left_ui=False,
                                              show_right_ui=False)
    except Exception as err:  # no GLFW window: driver or display problem
        raise RunError(f"MuJoCo's viewer could not open a window ({type(err).__name__}: "
                       f"{err}); on a machine without a GPU apt-get install "
                       "libgl1-mesa-dri libglx-mesa0") from err
    with viewer.lock():  # above the arena, nearly straight down, the whole arena framed
        lookat, distance, elevation, azimuth = arena_camera(
            scene.arena_size, float(model.vis.global_.fovy))
        viewer.cam.lookat[:] = lookat
        viewer.cam.distance = distance
        viewer.cam.elevation = elevation
        viewer.cam.azimuth = azimuth
    max_time = float(cfg.stop.max_time)
    with viewer:
        while viewer.is_running():
            t0 = time.perf_counter()
            if trial.sim_time < max_time:
                frame = trial.frame(trial.tick())
                with viewer.lock():
                    trial.world.visual()  # pose the drawn model at the new state
                    viewer.user_scn.ngeom = 0
                    decorate_scene(viewer.user_scn, frame, scene.robot_radius)
            viewer.sync()
            time.sleep(max(0.0, period - (time.perf_counter() - t0)))
    return 0


def main(args: argparse.Namespace) -> int:
    target = Path(args.target)
    kind = kind_of(target)
    if kind == "rerun":
        rrd = recording_of(target)
        if args.print_only:
            print(" ".join(rerun_command(rrd)))
            return 0
        return open_rerun(rrd)
    if args.print_only:
        print(f"MuJoCo viewer: {target} seed {args.seed}, the trial running live, links drawn")
        return 0
    return open_mujoco(args)
