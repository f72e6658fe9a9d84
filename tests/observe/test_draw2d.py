"""The numpy top-down drawing and the final picture."""

from __future__ import annotations

import imageio.v3 as iio
import numpy as np
import pytest
from observe_synth import make_frames, make_scene, run_observer
from pixels import count_near, not_blank

from swarm_mj.observe import colors
from swarm_mj.observe.base import Frame
from swarm_mj.observe.draw2d import TopDownCanvas
from swarm_mj.observe.final_picture import FinalPictureObserver
from swarm_mj.observe.raster import draw_segments, even_size


def test_even_size():
    assert even_size((641, 479)) == (640, 478)
    with pytest.raises(ValueError):
        even_size((1, 10))


def test_canvas_draws_states_links_and_arena(scene, frames):
    canvas = TopDownCanvas(scene, (401, 300), framing="arena")
    img = canvas.draw(frames[-1])
    assert img.shape == (300, 400, 3) and img.dtype == np.uint8
    assert not_blank(img)
    for rgb in (colors.PORT_RGB[0], colors.PORT_RGB[1], colors.STATE_RGB[2], colors.WALL_RGB):
        assert count_near(img, rgb, 10) > 20, rgb
    empty = canvas.draw(frames[0])  # no links yet
    assert count_near(canvas.map_pixels(empty), colors.PORT_RGB[1], 10) == 0


def test_world_to_pixel_is_y_up(scene):
    canvas = TopDownCanvas(scene, (200, 200), framing="arena", overlay=None)
    px = canvas.to_px([[0.0, 0.0], [0.5, 0.5]])
    assert px[0].tolist() == [100.0, 100.0]
    assert px[1, 0] > 100 and px[1, 1] < 100


def test_segments_clip_outside_image():
    img = np.zeros((10, 10, 3), dtype=np.uint8)
    draw_segments(img, np.array([[-50.0, 5.0]]), np.array([[50.0, 5.0]]), 3.6, np.array([90] * 3))
    assert (img[4:7, :, 0] == 90).all()  # within 1.3 px of the centre line: covered
    assert (img[7, :, 0] == 27).all() and (img[3, :, 0] == 27).all()  # 2 px: 30 % covered
    assert (img[:3, :, 0] == 0).all()  # 3 px and more: untouched


def test_zero_robots_draws_the_arena():
    scene = make_scene(1)
    f = make_frames(scene, 1)[0]
    f0 = Frame(
        step=0,
        sim_time=0.0,
        poses=np.zeros((0, 3)),
        connections=np.zeros((0, 2), int),
        links=np.zeros((0, 3), int),
        robot_state=np.zeros(0, np.int8),
        port_states=np.zeros((0, 2, 2), np.int8),
        gradients=np.zeros((0, 2), int),
        forces=np.zeros((0, 2)),
        ir=np.zeros((0, 8)),
        events=[],
        metrics=f.metrics,
    )
    img = TopDownCanvas(scene, (100, 100), framing="arena").draw(f0)
    assert count_near(img, colors.WALL_RGB, 10) > 0


def test_final_picture(tmp_path, scene, frames):
    path = tmp_path / "sub" / "final.png"
    run_observer(FinalPictureObserver(path, size=(640, 480)), scene, frames)
    img = iio.imread(path)
    assert img.shape[:2] == (480, 640)
    assert count_near(img, colors.PORT_RGB[0], 10) > 20
    assert count_near(img, colors.PORT_RGB[1], 10) > 20


def test_final_picture_record_keeps_a_reference_only(tmp_path):
    scene = make_scene(1000)
    frames = make_frames(scene, 2)
    obs = FinalPictureObserver(tmp_path / "final.png")
    obs.start(scene)
    obs.record(frames[0])
    obs.record(frames[1])
    assert obs._last is frames[1]
    assert not (tmp_path / "final.png").exists()  # nothing drawn before close


def test_final_picture_without_frames(tmp_path, scene):
    obs = FinalPictureObserver(tmp_path / "final.png", size=(100, 80))
    obs.start(scene)
    obs.close({})
    assert iio.imread(tmp_path / "final.png").shape[:2] == (80, 100)
