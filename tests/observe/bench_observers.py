"""Cost per ``record()`` of each sink, on synthetic frames (not collected by pytest).

    .venv/bin/python tests/observe/bench_observers.py [N ...]     (default: 20 1000)

Every tick is a video frame here (fps = 1 / control_period), the worst case; at a lower
fps the video sinks cost this much only on the ticks that make a frame.
"""

from __future__ import annotations

import dataclasses
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))

from observe_synth import TinyWorld, make_frames, make_scene, summary_of  # noqa: E402

import swarm_mj.observe  # noqa: E402,F401  (picks the headless GL backend first)
from swarm_mj.observe.final_picture import FinalPictureObserver  # noqa: E402
from swarm_mj.observe.rerun_sink import RerunObserver  # noqa: E402
from swarm_mj.observe.video2d import Video2DObserver  # noqa: E402
from swarm_mj.observe.video3d import Video3DObserver  # noqa: E402

STEPS = 40


def bench(make, scene, frames, world=None) -> float:
    """Mean seconds per record() (start and close excluded)."""
    obs = make()
    obs.start(scene)
    t0 = time.perf_counter()
    for f in frames:
        if world is not None:
            world.set_poses(f.poses)
        obs.record(f)
    dt = (time.perf_counter() - t0) / len(frames)
    obs.close(summary_of(frames))
    return dt


def main(sizes: list[int]) -> None:
    out = Path(tempfile.mkdtemp(prefix="bench_observers_"))
    fps = 10.0
    print(f"{'sink':38s}" + "".join(f"{n:>12d} robots" for n in sizes))
    rows: dict[str, list[float]] = {}
    for n in sizes:
        scene0 = make_scene(n)
        world = TinyWorld(scene0)
        scene = dataclasses.replace(scene0, world=world)
        frames = make_frames(scene, STEPS)
        cases = {
            "final picture (record only)": (lambda: FinalPictureObserver(out / "f.png"), None),
            "2D video 720x720, every tick": (
                lambda: Video2DObserver(out / "v.mp4", fps=fps, size=(720, 720)),
                None,
            ),
            "3D video 640x480, every tick (Mesa)": (
                lambda: Video3DObserver(out / "v3.mp4", fps=fps, size=(640, 480)),
                world,
            ),
            "rerun save, labels auto": (lambda: RerunObserver("save", out / "r.rrd"), None),
            "rerun save, labels on": (
                lambda: RerunObserver("save", out / "r2.rrd", labels=True),
                None,
            ),
        }
        for name, (make, w) in cases.items():
            rows.setdefault(name, []).append(bench(make, scene, frames, w))
    for name, costs in rows.items():
        print(f"{name:38s}" + "".join(f"{c * 1e3:>16.3f} ms" for c in costs))


if __name__ == "__main__":
    main([int(a) for a in sys.argv[1:]] or [20, 1000])
