"""``motion.home``: where searching robots head (the camera's centre)."""

import numpy as np
import pytest

from swarm_mj.config import load_experiment
from swarm_mj.sim import Trial


def trial(home: str) -> Trial:
    cfg = load_experiment("experiments/fig5_creature.toml", [f"motion.home={home}"])
    return Trial(cfg, 3)


@pytest.mark.parametrize("home", ["flock", "structure", "recruiters"])
def test_home_is_the_flock_the_structure_or_the_recruiters(home):
    tr = trial(home)
    poses = tr.world.poses
    n = tr.n
    inside = np.zeros(n, bool)
    inside[[0, 4, 7]] = True
    callers = np.zeros(n, bool)
    callers[7] = True
    centre = tr.camera.centre(poses, inside, callers)
    want = {"flock": poses[:, :2].mean(axis=0), "structure": poses[[0, 4, 7], :2].mean(axis=0),
            "recruiters": poses[7, :2]}[home]
    assert centre == pytest.approx(want)
    # nobody recruits any more: the recruiters' centre falls back to the structure's
    if home == "recruiters":
        none = np.zeros(n, bool)
        assert tr.camera.centre(poses, inside, none) == pytest.approx(poses[[0, 4, 7], :2].mean(0))


def test_searching_robots_head_for_the_structure_with_home_structure():
    # the first tick: only the seed is in the structure, so HOME heads for the seed
    tr = trial("structure")
    seen = {}
    step = tr.controller.step

    def spy(s):
        seen["centre"] = s.centre.copy()
        return step(s)

    tr.controller.step = spy
    tr.tick()
    assert seen["centre"] == pytest.approx(tr.world.poses[0, :2], abs=0.05)
