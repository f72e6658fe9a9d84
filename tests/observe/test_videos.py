"""The 2D and 3D videos, read back with imageio."""

from __future__ import annotations

import dataclasses

import imageio.v3 as iio
import numpy as np
import pytest
from observe_synth import TinyWorld, make_frames, make_scene, run_observer
from pixels import count_near, not_blank

from swarm_mj.errors import RunError
from swarm_mj.observe import colors
from swarm_mj.observe._video import FrameClock, expected_frame_count
from swarm_mj.observe.draw2d import TopDownCanvas
from swarm_mj.observe.video2d import Video2DObserver


def test_frame_clock_subsamples_and_repeats():
    clock = FrameClock(5.0)  # one frame per 0.2 s
    due = [clock.frames_due(0.1 * (k + 1)) for k in range(10)]  # ticks at 0.1 s
    assert due == [1, 0, 1, 0, 1, 0, 1, 0, 1, 0]
    clock = FrameClock(20.0)  # faster than the ticks: repeat
    assert [clock.frames_due(0.1 * k) for k in range(3)] == [1, 2, 2]
    assert expected_frame_count(0.1, 1.0, 5.0) == 5


def test_video2d(tmp_path, scene, frames):
    path = tmp_path / "v" / "top.mp4"
    obs = run_observer(Video2DObserver(path, fps=5.0, size=(321, 240)), scene, frames)
    video = iio.imread(path)
    n = expected_frame_count(frames[0].sim_time, frames[-1].sim_time, 5.0)
    assert n == 15 and obs.frames_written == n
    assert video.shape == (n, 240, 320, 3)
    assert all(not_blank(f) for f in video[:: max(1, n // 4)])
    last = video[-1]
    assert count_near(last, colors.PORT_RGB[0]) > 20  # X links, green
    assert count_near(last, colors.PORT_RGB[1]) > 20  # Y links, red
    map_of = TopDownCanvas(scene, (320, 240)).map_pixels  # without the legend's swatches
    assert count_near(map_of(video[0]), colors.PORT_RGB[1]) < 5  # no links yet


def test_video2d_without_frames(tmp_path, scene):
    path = tmp_path / "empty.mp4"
    obs = Video2DObserver(path, size=(64, 64))
    obs.start(scene)
    obs.close({})
    assert iio.imread(path).shape[0] == 1


@pytest.fixture(scope="module")
def renderable():
    import mujoco

    try:
        m = mujoco.MjModel.from_xml_string("<mujoco><worldbody/></mujoco>")
        mujoco.Renderer(m, 16, 16).close()
    except Exception as err:  # no EGL / OSMesa: scripts/install-render-deps.sh
        pytest.skip(f"no offscreen OpenGL here: {err}")


def test_video3d(tmp_path, renderable):
    from swarm_mj.observe.video3d import Video3DObserver

    scene0 = make_scene(10)
    world = TinyWorld(scene0)
    scene = dataclasses.replace(scene0, world=world)
    frames = make_frames(scene, 24)
    path = tmp_path / "3d.mp4"
    obs = Video3DObserver(path, fps=5.0, size=(240, 200))
    obs.start(scene)
    for f in frames:
        world.set_poses(f.poses)
        obs.record(f)
    obs.close({})
    video = iio.imread(path)
    n = expected_frame_count(frames[0].sim_time, frames[-1].sim_time, 5.0)
    assert video.shape == (n, 200, 240, 3)
    assert not_blank(video[-1])
    last = video[-1].astype(np.int64)
    # links are drawn as matte capsules: look for X-blue pixels (green about 0.64 of blue,
    # where a recruiting robot's blue has far less green) and Y-vermillion ones
    r, g, b = last[..., 0], last[..., 1], last[..., 2]
    x_blue = (b > r + 60) & (g > 0.45 * b) & (g < 0.85 * b)
    y_vermillion = (r > g + 80) & (r > b + 80)
    assert x_blue.sum() > 10 and y_vermillion.sum() > 10


def test_video3d_needs_a_world(tmp_path, scene):
    from swarm_mj.observe.video3d import Video3DObserver

    with pytest.raises(RunError, match="world"):
        Video3DObserver(tmp_path / "x.mp4").start(scene)


def test_video3d_software_gl_turns_shadows_off(tmp_path, renderable):
    from swarm_mj.observe.video3d import Video3DObserver, software_gl

    scene0 = make_scene(3)
    scene = dataclasses.replace(scene0, world=TinyWorld(scene0))
    obs = Video3DObserver(tmp_path / "s.mp4", size=(64, 64))
    obs.start(scene)
    try:
        assert obs.shadows is (not software_gl(obs._renderer))
    finally:
        obs.close({})
