"""Locomotion end to end: the travel metrics, the experiment's validation, and one short
fixed-seed run of move_creature in which the grown creature moves towards its goal."""

from pathlib import Path

import numpy as np
import pytest

from swarm_mj.config import load_experiment
from swarm_mj.errors import UserError
from swarm_mj.sim import run_trial
from swarm_mj.sim.travel import TravelTracker

ROOT = Path(__file__).resolve().parents[1]
MOVE = ROOT / "experiments" / "move_creature.toml"


def test_travel_metrics_project_on_the_goal_direction_and_count_lost_links():
    tr = TravelTracker(goal=np.array([10.0, 0.0]), travel=1.0, min_match=0.9, duration=50.0)
    poses = np.array([[0.0, 0.0, 0.0], [0.2, 0.0, 0.0], [5.0, 5.0, 0.0]])
    links = np.array([[0, 1, 0]])
    tr.start(2.0, poses, np.array([True, True, False]), links)
    moved = poses + [1.5, 0.7, 0.0]  # 1.5 m towards the goal, 0.7 m across
    moved[2] += [-40.0, 0.0, 0.0]  # a free robot: not part of the centroid
    for k in range(10):
        tr.record(3.0 + k, moved, links if k < 9 else links[:0], "match" if k else "partial")
    m = tr.metrics()
    assert m["centroid_travel_m"] == pytest.approx(1.5)
    assert m["centroid_speed_mps"] == pytest.approx(1.5 / 10.0)
    assert m["match_fraction_moving"] == pytest.approx(0.9)
    assert m["links_lost"] == 1 and m["link_length_max_m"] == pytest.approx(0.2)
    assert m["locomotion_success"] and tr.reached() and not tr.over(51.0 - 1e-3)
    tr.match_ticks = 8
    assert not tr.success()  # 80 % match < 90 %


def test_locomotion_keys_are_validated(tmp_path):
    bad = tmp_path / "bad.toml"
    text = MOVE.read_text()
    bad.write_text(text.replace('leader = "head"', 'leader = "tail"'))
    with pytest.raises(UserError) as err:
        load_experiment(bad)
    assert err.value.where == "locomotion.leader" and "head, foot" in str(err.value)
    bad.write_text(text.replace("goal = [4.2, 0.0]", "goal = [4.2]"))
    with pytest.raises(UserError) as err:
        load_experiment(bad)
    assert err.value.where == "locomotion.goal"
    with pytest.raises(UserError) as err:
        load_experiment(MOVE, ["locomotion.min_match=1.5"])
    assert err.value.where == "locomotion.min_match"
    for key in ("approach=-0.1", "square=11.0", "square=\"fast\""):
        with pytest.raises(UserError) as err:
            load_experiment(MOVE, [f"locomotion.{key}"])
        assert err.value.where == "locomotion." + key.split("=")[0]


def test_move_creature_grows_then_travels_towards_the_goal_as_one():
    cfg = load_experiment(MOVE, ["locomotion.travel=0.4"])
    m = run_trial(cfg, 1)
    assert m["phenotype"] == "match" and m["completed"] is True
    assert m["t_travel_start_s"] is not None and m["t_travel_start_s"] > m["t_complete_s"]
    assert m["centroid_travel_m"] >= 0.4 and m["match_fraction_moving"] == 1.0
    assert m["links_lost"] == 0 and m["link_length_max_m"] < cfg.medium.cutoff
    assert 0.01 < m["centroid_speed_mps"] <= cfg.locomotion.speed


def test_steering_to_an_object_needs_an_object(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(MOVE.read_text().replace('leader = "head"', 'leader = "head"\nsteer = "object"'))
    with pytest.raises(UserError) as err:
        load_experiment(bad)
    assert err.value.where == "locomotion.steer"


def test_push_box_pushes_the_box_into_its_goal_zone():
    cfg = load_experiment(ROOT / "experiments" / "push_box.toml")
    zone = cfg.objects.goals[0]
    start = np.hypot(*np.subtract(cfg.objects.items[0]["pos"], zone["pos"]))
    # the bar: a zone 2 m away or more, a box twice as heavy as a robot (0.274 kg wheeled)
    assert start - zone["radius"] >= 2.0 and cfg.objects.items[0]["mass"] >= 2 * 0.274
    m = run_trial(cfg, 0)
    assert m["phenotype"] == "match" and m["completed"] is True
    assert m["t_travel_start_s"] is not None and m["t_object_in_goal_s"] is not None
    assert m["t_object_in_goal_s"] > m["t_travel_start_s"]
    assert m["object_goal_distance_m"] <= zone["radius"]  # the box's centre in the zone
    assert m["match_fraction_moving"] == 1.0 and m["links_lost"] == 0


def test_pushing_towards_a_point_outside_the_judged_zone_is_refused():
    push = ROOT / "experiments" / "push_box.toml"
    with pytest.raises(UserError) as err:
        load_experiment(push, ["locomotion.goal=[0.0, 1.0]"])
    assert err.value.where == "locomotion.goal"
    assert "objects.goals[0]" in str(err.value)


def test_a_goal_that_is_not_a_point_names_the_key_and_a_point():
    with pytest.raises(UserError) as err:
        load_experiment(MOVE, ["locomotion.goal=[1]"])
    assert str(err.value).endswith("locomotion.goal: found [1] (list), expected a pair [x, y] "
                                   "in m")
