"""Roles, goal zones and movable objects in the 2D drawing, the final picture and the
rerun recording."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from observe_synth import make_frames, make_scene, run_observer

from swarm_mj.observe.draw2d import TopDownCanvas
from swarm_mj.observe.final_picture import render_final_picture
from swarm_mj.observe.move_layer import GOAL_RGB, OBJECT_RGB, role_rgb

BOX = {"kind": "box", "pos": (0.0, 0.0), "size": (0.12, 0.08, 0.04), "mass": 0.5,
       "friction": 0.4, "yaw": 0.0}
CYL = {"kind": "cylinder", "pos": (0.0, 0.0), "size": (0.1, 0.04), "mass": 0.5,
       "friction": 0.4, "yaw": 0.0}


def scene_and_frame():
    scene = dataclasses.replace(make_scene(6, arena=2.0), role_names=("head", "foot"),
                                goals=[{"pos": (-0.6, 0.5), "radius": 0.2}],
                                objects=[BOX, CYL], obstacles=[])
    frame = make_frames(scene, 8)[-1]
    roles = np.zeros(6, dtype=np.int8)
    roles[0], roles[4] = 1, 2
    objects = np.array([[0.6, -0.5, 0.3], [-0.6, -0.5, 0.0]])
    return scene, dataclasses.replace(frame, roles=roles, objects=objects)


def test_top_down_drawing_shows_goal_zones_objects_and_role_marks():
    scene, frame = scene_and_frame()
    canvas = TopDownCanvas(scene, (800, 600), framing="arena")
    img = canvas.draw(frame)
    at = lambda xy: img[tuple(np.round(canvas.to_px(np.array(xy))[0, ::-1]).astype(int))]  # noqa: E731
    assert np.array_equal(at([-0.6, 0.5]), GOAL_RGB)
    assert np.array_equal(at([0.6, -0.5]), OBJECT_RGB)  # the box's centre
    assert np.array_equal(at([-0.6, -0.5]), OBJECT_RGB)  # the cylinder's
    assert np.array_equal(at(frame.poses[0, :2]), role_rgb([1])[0])
    assert np.array_equal(at(frame.poses[4, :2]), role_rgb([2])[0])
    assert [e.label for e in canvas.entries if e.kind == "role"] == ["head", "foot"]


def test_final_picture_draws_them_too():
    scene, frame = scene_and_frame()
    plain = render_final_picture(dataclasses.replace(scene, goals=[], objects=[],
                                                     role_names=()),
                                 dataclasses.replace(frame, roles=None, objects=None),
                                 (800, 500), framing="arena")
    full = render_final_picture(scene, frame, (800, 500), framing="arena")
    diff = np.any(plain != full, axis=-1)
    assert diff.sum() > 500
    near_goal = np.all(np.abs(full.astype(int) - GOAL_RGB) <= 3, axis=-1)
    assert near_goal.sum() > 200


def test_rerun_recording_has_goals_objects_and_named_roles(tmp_path):
    pytest.importorskip("rerun")
    from rrd_rows import rows_of

    from swarm_mj.observe.rerun_sink import RerunObserver

    scene, frame = scene_and_frame()
    path = tmp_path / "rec.rrd"
    run_observer(RerunObserver("save", path, recording_id="t"), scene, [frame])
    assert rows_of(path, "/world/goals")
    roles = rows_of(path, "/world/roles")[-1]
    labels = [v for k, v in roles.items() if k.endswith("labels")][0]
    assert labels == ["head", "foot"]
    assert rows_of(path, "/world/objects/boxes") and rows_of(path, "/world/objects/cylinders")
