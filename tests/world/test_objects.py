"""Movable objects: validation and placement, MuJoCo bodies that robots push, the IR ray
cast sees them exactly as the rangefinder does, in both fidelities."""

from __future__ import annotations

import numpy as np
import pytest

from swarm_mj.errors import UserError
from swarm_mj.world import World, WorldConfig
from swarm_mj.world.object_specs import (
    check_goal,
    check_item,
    check_placement,
    footprint_radius,
)

BOX = check_item("t.toml", "objects.items[0]", {"kind": "box", "pos": [0.0, 0.0],
                                                "size": [0.1, 0.06, 0.04], "mass": 0.6,
                                                "friction": 0.3, "yaw": 0.4})
CYL = check_item("t.toml", "objects.items[1]", {"kind": "cylinder", "pos": [0.3, 0.25],
                                                "radius": 0.08, "mass": 0.3})


@pytest.mark.parametrize("item, where", [
    ({"kind": "sphere", "pos": [0, 0]}, "objects.items[0].kind"),
    ({"kind": "box", "pos": [0, 0]}, "objects.items[0].size"),
    ({"kind": "box", "pos": [0, 0], "size": [0.1, 0.1]}, "objects.items[0].size"),
    ({"kind": "box", "pos": [0, 0], "size": [0.1, 0.1, 0.1], "mass": -1},
     "objects.items[0].mass"),
    ({"kind": "cylinder", "pos": [0, 0], "radius": 0.1, "size": 1}, "objects.items[0].size"),
    ({"kind": "cylinder", "pos": [0], "radius": 0.1}, "objects.items[0].pos"),
    ({"kind": "cylinder", "pos": [0, 0], "radius": "big"}, "objects.items[0].radius"),
    # lower than the IR sensors' plane: the robots could not see it
    ({"kind": "box", "pos": [0, 0], "size": [0.1, 0.1, 0.01]}, "objects.items[0].size[2]"),
    ({"kind": "cylinder", "pos": [0, 0], "radius": 0.1, "height": 0.02},
     "objects.items[0].height"),
])
def test_bad_object_tables_name_the_key(item, where):
    with pytest.raises(UserError) as err:
        check_item("t.toml", "objects.items[0]", item)
    assert err.value.where == where


def test_defaults_goals_and_placement_checks():
    assert CYL["friction"] == 0.4 and CYL["yaw"] == 0.0 and CYL["size"] == (0.08, 0.04)
    assert footprint_radius(BOX) == pytest.approx(np.hypot(0.1, 0.06))
    assert check_goal("t", "g", {"pos": [1, 2], "radius": 0.3}) == {"pos": (1.0, 2.0),
                                                                     "radius": 0.3}
    with pytest.raises(UserError, match="radius"):
        check_goal("t", "g", {"pos": [1, 2]})
    check_placement("t", (BOX, CYL), (1.0, 1.0), ())
    with pytest.raises(UserError, match="inside the 0.2 x 1 m arena"):
        check_placement("t", (BOX,), (0.2, 1.0), ())
    with pytest.raises(UserError, match="clear of objects.items"):
        check_placement("t", (BOX, {**CYL, "pos": (0.1, 0.0)}), (1.0, 1.0), ())
    # static obstacles: the box's footprint disc (radius 0.1166 m) against a box and a disc
    wall = {"kind": "box", "pos": (0.15, 0.0), "size": (0.05, 0.3)}  # 0.10 m away
    post = {"kind": "cylinder", "pos": (0.0, -0.15), "radius": 0.05}  # 0.10 m away
    with pytest.raises(UserError, match=r"items\[0\].pos: found \[0, 0\], expected a position "
                       r"clear of world.obstacles\[0\]"):
        check_placement("t", (BOX,), (1.0, 1.0), (wall,))
    with pytest.raises(UserError, match=r"clear of world.obstacles\[1\]"):
        check_placement("t", (BOX,), (1.0, 1.0), ({**wall, "pos": (0.3, 0.0)}, post))
    check_placement("t", (BOX,), (1.0, 1.0), ({**wall, "pos": (0.3, 0.0)},
                                              {**post, "pos": (0.0, -0.3)}))


@pytest.mark.parametrize("fidelity", ["planar", "wheeled"])
def test_robots_are_placed_clear_of_objects_and_see_them_like_the_rangefinder(fidelity):
    cfg = WorldConfig(n_robots=30, fidelity=fidelity, arena_size=(1.0, 0.95),
                      objects=(BOX, CYL), ir_range=0.06)
    world = World(cfg, np.random.default_rng(1))
    obj = world.objects.poses(world.data)
    assert np.allclose(obj[:, :2], [[0.0, 0.0], [0.3, 0.25]], atol=1e-3)
    assert obj[0, 2] == pytest.approx(0.4, abs=1e-3)
    for k, it in enumerate((BOX, CYL)):
        gap = np.hypot(*(world.poses[:, :2] - obj[k, :2]).T) - footprint_radius(it)
        assert np.all(gap >= world.robot_radius)
    rng = np.random.default_rng(2)
    hits = 0
    # planar: drive into the objects a bit (hit, seen, moved); wheeled robots tilt when
    # driven, which the floor-plane ray cast ignores (docs/world.md): compared at rest
    for _ in range(3 if fidelity == "planar" else 1):
        if fidelity == "planar":
            world.step(rng.uniform(-1, 1, (30, 2)) * world.max_wheel_speed)
        fast, ref = world.ir_ranges(), world.ir_ranges_mujoco()
        np.testing.assert_allclose(fast, ref, atol=1e-6, rtol=0)
        hits += int(np.sum(ref < cfg.ir_range))
    assert hits > 0


@pytest.mark.parametrize("fidelity", ["planar", "wheeled"])
def test_a_robot_pushes_a_box_that_friction_stops(fidelity):
    # one robot cannot push 0.6 kg on wheels (its wheels' traction): a lighter box there
    box = {**BOX, "pos": (0.2, 0.0), "yaw": 0.0, "mass": 0.6 if fidelity == "planar" else 0.2}
    cfg = WorldConfig(n_robots=1, fidelity=fidelity, arena_size=(2.0, 1.0), objects=(box,),
                      placement_size=(0.12, 0.12))
    world = World(cfg, np.random.default_rng(0))
    from tests.world.test_raycast import _set_pose

    _set_pose(world, 0, 0.0, 0.0, 0.0)
    for _ in range(30):  # 3 s forward at 0.1 m/s
        world.step(np.full((1, 2), 0.1 / world.wheel_radius))
    moved = world.objects.poses(world.data)[0, 0] - 0.2
    assert 0.03 < moved < 0.35
    for _ in range(20):  # the robot stops: friction stops the box too
        world.step(np.zeros((1, 2)))
    x1 = world.objects.poses(world.data)[0, 0]
    for _ in range(10):
        world.step(np.zeros((1, 2)))
    assert abs(world.objects.poses(world.data)[0, 0] - x1) < 1e-3


def test_unknown_keys_of_objects_goals_and_obstacles_are_named_with_what_is_allowed():
    from swarm_mj.config import _check_obstacle

    with pytest.raises(UserError) as err:
        check_item("t.toml", "objects.items[0]", {"kind": "box", "pos": [0, 0], "colour": 1,
                                                  "zz": 2, "size": [0.1, 0.1, 0.04]})
    assert str(err.value) == ("t.toml: objects.items[0].colour: found an unknown key, expected "
                              "one of friction, kind, mass, pos, size, yaw")
    with pytest.raises(UserError) as err:
        check_goal("t.toml", "objects.goals[0]", {"pos": [0, 0], "radius": 0.2, "r": 1})
    assert str(err.value) == ("t.toml: objects.goals[0].r: found an unknown key, expected "
                              "pos, radius")
    with pytest.raises(UserError) as err:
        _check_obstacle("t.toml", "world.obstacles[0]", {"kind": "cylinder", "pos": [0, 0],
                                                         "radius": 0.1, "size": 1})
    assert str(err.value) == ("t.toml: world.obstacles[0].size: found an unknown key, "
                              "expected one of kind, pos, radius")
